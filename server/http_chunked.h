/*
** http_chunked: an incremental reader of the chunked transfer coding
** (RFC 9112 section 7.1), strict and in bounded memory, for the gate's
** relay (http_relay.c): creepd reads a chunked request body itself, so
** that libmicrohttpd's own chunk parser, whose errors are HTML pages,
** only ever sees a stream the relay wrote.  It keeps no bytes, only its
** state: the body may arrive split at any byte.
**
**   chunked-body = *chunk last-chunk trailer-section CRLF
**   chunk        = chunk-size [ chunk-ext ] CRLF chunk-data CRLF
**   chunk-ext    = *( BWS ";" BWS token [ BWS "=" BWS ( token / quoted-string ) ] )
**
** Every line ends in CRLF; a chunk line (size and extensions) is at most
** HTTP_CHUNK_LINE_MAX bytes, the trailer section at most the bound given;
** trailer fields are checked as header fields are (http_head.c) and
** dropped.  A refusal names the rule broken.
*/
#ifndef CREEPD_HTTP_CHUNKED_H
#define CREEPD_HTTP_CHUNKED_H

#include <stddef.h>
#include <stdint.h>

#define HTTP_CHUNK_LINE_MAX 4096

typedef struct http_chunked {
  int state;
  uint64_t size;             /* data of the current chunk still to come */
  size_t line_bytes;         /* of the chunk line being read */
  int after_bws;             /* its last byte was a space or tab */
  size_t trailer_bytes, max_trailer_bytes;
  const char *error;         /* the rule broken, once refused */
} http_chunked;

void http_chunked_init(http_chunked *p, size_t max_trailer_bytes);

/* Reads in[0, n) up to the end of the next piece of chunk data (at most
** max_data bytes of it), the body's end, or a refusal; returns the bytes
** consumed, and in *data, *data_len the piece of body among them (length
** 0: none).  Call again with the rest. */
size_t http_chunked_next(http_chunked *p, const char *in, size_t n, size_t max_data,
                         const char **data, size_t *data_len);

/* 1 once the final CRLF is read (bytes after it are not the body's). */
int http_chunked_done(const http_chunked *p);
/* The rule broken, or NULL. */
const char *http_chunked_error(const http_chunked *p);
/* Data bytes the current chunk's size still announces. */
uint64_t http_chunked_announced(const http_chunked *p);

#endif
