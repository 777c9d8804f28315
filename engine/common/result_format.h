/*
** result_format: the few shared pieces of the readable result summaries
** that kinds write for creepctl (cr_kind.format_result), so that every
** kind's summary lines up the same way:
**     "  label                value unit"
*/
#ifndef CR_RESULT_FORMAT_H
#define CR_RESULT_FORMAT_H

#include <jansson.h>
#include <stdio.h>

/* A number as %.6g (integers exactly), booleans as yes/no, a string as it
** is, "-" when absent or null. */
void cr_format_number(char *buf, size_t n, const json_t *value);

/* One "  label  value" line. */
void cr_format_row(FILE *out, const char *label, const char *value);

/* One line of a number (cr_format_number) with its unit when it is one. */
void cr_format_row_number(FILE *out, const char *label, const json_t *value,
                          const char *unit);

/* Why a value is missing: a result that cannot give a number gives null
** and, beside it, "KEY_reason": a sentence (issue 18).  This sets that
** reason when obj.key is null (and nothing otherwise), so a result builder
** calls it once per measured field after packing its numbers. */
void cr_result_reason_if_null(json_t *obj, const char *key, const char *reason, int *ok);

/* cr_format_number of obj.key; for a null with a reason, "- (REASON)". */
void cr_format_measured(char *buf, size_t n, const json_t *obj, const char *key);

#endif
