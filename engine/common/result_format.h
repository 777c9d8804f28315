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

#endif
