/*
** result_summary: a result's text summary, made once per job (see
** result_summary.h).
*/
#include "result_summary.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "atomic_file.h"

char *result_summary_text(const cr_kind *k, const json_t *result, size_t *len) {
  char *text = NULL;
  *len = 0;
  FILE *out = open_memstream(&text, len);
  if (!out) return NULL;
  if (k && k->format_result) k->format_result(result, out);
  else json_dumpf(result, out, JSON_INDENT(2));
  /* open_memstream reports a failed allocation only through its stream. */
  int failed = ferror(out);
  if (fclose(out) != 0 || failed) {
    free(text);
    return NULL;
  }
  return text;
}

int result_summary_write(const cr_kind *k, const json_t *result, const char *path) {
  size_t len;
  char *text = result_summary_text(k, result, &len);
  if (!text) {
    errno = ENOMEM;
    return -1;
  }
  int rc = cr_file_write_atomic(path, text, len);
  int saved = errno;
  free(text);
  errno = saved;
  return rc;
}
