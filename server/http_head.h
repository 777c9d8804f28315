/*
** http_head: the strict check of one HTTP/1.x request head (request line
** and header fields, up to the blank line), made before libmicrohttpd sees
** the request (http_gate.c).  MHD 0.9.75 is lax where a lax parser lets a
** request be read two ways (request smuggling): it takes Content-Length
** together with Transfer-Encoding, several Content-Lengths, and a space
** before a header's colon.  Everything refused here is refused with a status
** and a sentence naming the rule, answered as the JSON error object.
*/
#ifndef CREEPD_HTTP_HEAD_H
#define CREEPD_HTTP_HEAD_H

#include <stddef.h>
#include <stdint.h>

typedef struct http_head {
  size_t len;              /* bytes of the head, through its blank line */
  char method[16];
  char path[256];          /* the target up to '?', cut to fit */
  int has_length;          /* a Content-Length was given: */
  uint64_t content_length;
  int chunked;             /* Transfer-Encoding: chunked */
} http_head;

/* 1 if c may be in a token (RFC 9110 tchar): a field or method name. */
int http_head_tchar(unsigned char c);

/* Where the head of buf ends (just past "\r\n\r\n"); 0: not complete yet. */
size_t http_head_end(const char *buf, size_t n);

/* Checks the complete head buf[0, len); 0 when it is acceptable, else the
** HTTP status to answer (400, 505) with why in message. */
int http_head_check(const char *buf, size_t len, http_head *out, char *message,
                    size_t message_len);

#endif
