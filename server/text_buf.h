/*
** text_buf: a growing, always NUL-terminated text buffer for the writers
** that build an answer piece by piece (canonical JSON, CSV exports).  After
** an allocation failure every later put is ignored and failed stays set, so
** a writer checks once at the end.
*/
#ifndef CREEPD_TEXT_BUF_H
#define CREEPD_TEXT_BUF_H

#include <stddef.h>

typedef struct text_buf {
  char *p;
  size_t len, cap;
  int failed;
} text_buf;

void text_buf_put(text_buf *b, const char *s, size_t n);

#endif
