/*
** http_chunked: the strict chunked-body reader (see http_chunked.h), a
** state machine that takes one byte at a time outside chunk data.
*/
#include "http_chunked.h"

#include "http_head.h"

enum {
  SIZE_FIRST,      /* the first hex digit of a chunk size */
  SIZE,            /* more digits, an extension or CR */
  EXT_SEMI,        /* BWS, then ';' or CR */
  EXT_NAME_START,  /* BWS, then a token */
  EXT_NAME,
  EXT_AFTER_NAME,  /* BWS, then '=', ';' or CR */
  EXT_VALUE_START, /* BWS, then a token or a quoted string */
  EXT_TOKEN,
  EXT_QUOTED,
  EXT_QUOTED_PAIR,
  SIZE_LF,
  DATA,
  DATA_CR,
  DATA_LF,
  TRAILER_START,   /* a field line or the final CRLF */
  TRAILER_NAME,
  TRAILER_VALUE,
  TRAILER_LF,
  FINAL_LF,
  DONE,
  REFUSED
};

void http_chunked_init(http_chunked *p, size_t max_trailer_bytes) {
  *p = (http_chunked){.state = SIZE_FIRST, .max_trailer_bytes = max_trailer_bytes};
}

int http_chunked_done(const http_chunked *p) { return p->state == DONE; }

const char *http_chunked_error(const http_chunked *p) { return p->error; }

uint64_t http_chunked_announced(const http_chunked *p) {
  return p->state == DATA ? p->size : 0;
}

static int refuse(http_chunked *p, const char *rule) {
  p->state = REFUSED;
  p->error = rule;
  return REFUSED;
}

static int hex_value(unsigned char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

static int is_bws(unsigned char c) { return c == ' ' || c == '\t'; }

/* The line's end: CR here, LF next.  Whitespace is allowed only before
** ';' and '=' (BWS), not before the line's end. */
static int line_end(http_chunked *p, unsigned char c, int next, int after_bws) {
  if (c == '\r' && after_bws) return refuse(p, "a chunk line must not end in whitespace");
  if (c == '\r') return p->state = next;
  if (c == '\n') return refuse(p, "a chunk line must end in CRLF, not a bare LF");
  return -1;
}

/* The state after a size line's CRLF. */
static int after_size_line(http_chunked *p) {
  p->line_bytes = 0;
  return p->state = p->size ? DATA : TRAILER_START;
}

static int size_digit(http_chunked *p, unsigned char c) {
  int v = hex_value(c);
  if (v < 0) return -1;
  if (p->size > (UINT64_MAX >> 4)) return refuse(p, "a chunk size must fit in 64 bits");
  p->size = (p->size << 4) | (uint64_t)v;
  return p->state = SIZE;
}

/* One byte of a chunk line: the size and its extensions. */
static int size_line_byte(http_chunked *p, unsigned char c) {
  if (++p->line_bytes > HTTP_CHUNK_LINE_MAX)
    return refuse(p, "a chunk line (size and extensions) must be at most 4096 bytes");
  int s = p->state, after_bws = p->after_bws;
  p->after_bws = is_bws(c);
  switch (s) {
  case SIZE_FIRST:
    if (size_digit(p, c) < 0) return refuse(p, "a chunk size must be hexadecimal digits");
    return p->state;
  case SIZE:
    if (size_digit(p, c) >= 0) return p->state;
    /* the size ends here */
    /* fall through */
  case EXT_SEMI:
    if (c == ';') return p->state = EXT_NAME_START;
    if (is_bws(c)) return p->state = EXT_SEMI;
    if (line_end(p, c, SIZE_LF, after_bws) >= 0) return p->state;
    return refuse(p, s == SIZE ? "a chunk size must be hexadecimal digits"
                               : "a chunk extension must start with ';'");
  case EXT_NAME_START:
    if (is_bws(c)) return s;
    if (http_head_tchar(c)) return p->state = EXT_NAME;
    return refuse(p, "a chunk extension's name must be a token");
  case EXT_NAME:
  case EXT_AFTER_NAME:
    if (s == EXT_NAME && http_head_tchar(c)) return s;
    if (is_bws(c)) return p->state = EXT_AFTER_NAME;
    if (c == '=') return p->state = EXT_VALUE_START;
    if (c == ';') return p->state = EXT_NAME_START;
    if (line_end(p, c, SIZE_LF, after_bws) >= 0) return p->state;
    return refuse(p, "a chunk extension's name must be a token");
  case EXT_VALUE_START:
    if (is_bws(c)) return s;
    if (c == '"') return p->state = EXT_QUOTED;
    if (http_head_tchar(c)) return p->state = EXT_TOKEN;
    return refuse(p, "a chunk extension's value must be a token or a quoted string");
  case EXT_TOKEN:
    if (http_head_tchar(c)) return s;
    if (is_bws(c)) return p->state = EXT_SEMI;
    if (c == ';') return p->state = EXT_NAME_START;
    if (line_end(p, c, SIZE_LF, after_bws) >= 0) return p->state;
    return refuse(p, "a chunk extension's value must be a token or a quoted string");
  case EXT_QUOTED:
  case EXT_QUOTED_PAIR:
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return refuse(p, "a chunk extension's quoted string must not hold control characters");
    if (s == EXT_QUOTED_PAIR) return p->state = EXT_QUOTED;
    if (c == '\\') return p->state = EXT_QUOTED_PAIR;
    return c == '"' ? (p->state = EXT_SEMI) : s;
  default: /* SIZE_LF */
    if (c == '\n') return after_size_line(p);
    return refuse(p, "a chunk line must end in CRLF, not a bare CR");
  }
}

/* One byte of the trailer section. */
static int trailer_byte(http_chunked *p, unsigned char c) {
  if (++p->trailer_bytes > p->max_trailer_bytes)
    return refuse(p, "the trailer section must be at most max_header_bytes");
  switch (p->state) {
  case TRAILER_START:
    if (c == '\r') return p->state = FINAL_LF;
    if (is_bws(c)) return refuse(p, "obsolete line folding is not accepted in trailers");
    if (http_head_tchar(c)) return p->state = TRAILER_NAME;
    return refuse(p, p->trailer_bytes == 1
                         ? "after the last chunk only trailer fields and a CRLF may follow"
                         : "a trailer field's name must be a token");
  case TRAILER_NAME:
    if (http_head_tchar(c)) return p->state;
    if (c == ':') return p->state = TRAILER_VALUE;
    return refuse(p, "a trailer field's name must be a token directly followed by ':'");
  case TRAILER_VALUE:
    if (c == '\r') return p->state = TRAILER_LF;
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return refuse(p, "a trailer field's value must not hold control characters");
    return p->state;
  case TRAILER_LF:
    if (c == '\n') return p->state = TRAILER_START;
    return refuse(p, "a trailer line must end in CRLF");
  default: /* FINAL_LF */
    if (c == '\n') return p->state = DONE;
    return refuse(p, "the chunked body must end in CRLF after the last chunk");
  }
}

/* One byte after a chunk's data. */
static int data_end_byte(http_chunked *p, unsigned char c) {
  if (p->state == DATA_CR && c == '\r') return p->state = DATA_LF;
  if (p->state == DATA_LF && c == '\n') return p->state = SIZE_FIRST;
  return refuse(p, "chunk data must be followed by CRLF (its size was wrong)");
}

size_t http_chunked_next(http_chunked *p, const char *in, size_t n, size_t max_data,
                         const char **data, size_t *data_len) {
  *data = NULL;
  *data_len = 0;
  size_t at = 0;
  while (at < n && p->state != DONE && p->state != REFUSED) {
    if (p->state == DATA) {
      if (max_data == 0) break;
      size_t take = n - at < max_data ? n - at : max_data;
      if (take > p->size) take = (size_t)p->size;
      *data = in + at;
      *data_len = take;
      p->size -= take;
      if (p->size == 0) p->state = DATA_CR;
      return at + take;
    }
    unsigned char c = (unsigned char)in[at++];
    if (p->state <= SIZE_LF) size_line_byte(p, c);
    else if (p->state <= DATA_LF) data_end_byte(p, c);
    else trailer_byte(p, c);
  }
  return at;
}
