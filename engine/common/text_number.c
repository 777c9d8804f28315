/*
** text_number: checked numbers from the fields of a line (text_number.h).
*/
#include "text_number.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>

static const char *skip_space(const char *p) {
  while (*p && isspace((unsigned char)*p)) p++;
  return p;
}

/* The field ends at the end of the line or at a space. */
static int field_ends(const char *end) {
  return *end == '\0' || isspace((unsigned char)*end);
}

cr_text_status cr_text_ll(const char **p, long long lo, long long hi, long long *out) {
  const char *s = skip_space(*p);
  if (!*s) return CR_TEXT_NONE;
  char *end;
  errno = 0;
  long long v = strtoll(s, &end, 10);
  if (end == s || !field_ends(end)) return CR_TEXT_NOT_NUMBER;
  *p = end;
  if (errno == ERANGE || v < lo || v > hi) return CR_TEXT_RANGE;
  *out = v;
  return CR_TEXT_OK;
}

cr_text_status cr_text_double(const char **p, double *out) {
  const char *s = skip_space(*p);
  if (!*s) return CR_TEXT_NONE;
  char *end;
  double v = strtod(s, &end);
  if (end == s || !field_ends(end)) return CR_TEXT_NOT_NUMBER;
  *p = end;
  *out = v;
  return CR_TEXT_OK;
}

int cr_text_end(const char *p) { return *skip_space(p) == '\0'; }
