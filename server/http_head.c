/*
** http_head: strict request-head check (see http_head.h).  The grammar is
** RFC 9112's, without its leniencies: lines end in CRLF, no obsolete line
** folding, a field name is a token directly followed by ':'.
*/
#include "http_head.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

/* RFC 9110 tchar. */
int http_head_tchar(unsigned char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c && strchr("!#$%&'*+-.^_`|~", c));
}

size_t http_head_end(const char *buf, size_t n) {
  for (size_t i = 3; i < n; i++)
    if (buf[i] == '\n' && buf[i - 1] == '\r' && buf[i - 2] == '\n' && buf[i - 3] == '\r')
      return i + 1;
  return 0;
}

typedef struct checker {
  http_head *h;
  char *msg;
  size_t msg_len;
  int hosts, lengths, encodings;
} checker;

static int refuse(checker *k, int status, const char *what, size_t wlen, const char *why) {
  int n = (int)(wlen > 60 ? 60 : wlen);
  snprintf(k->msg, k->msg_len, "malformed request: %s (\"%.*s\")", why, n, what);
  return status;
}

/* "METHOD SP target SP HTTP/1.x" */
static int check_request_line(checker *k, const char *p, size_t n) {
  size_t m = 0;
  while (m < n && http_head_tchar((unsigned char)p[m])) m++;
  if (m == 0 || m >= sizeof k->h->method || m >= n || p[m] != ' ')
    return refuse(k, 400, p, n, "the request line must be METHOD SP TARGET SP HTTP-VERSION");
  memcpy(k->h->method, p, m);
  k->h->method[m] = '\0';
  size_t t0 = m + 1, t = t0;
  while (t < n && (unsigned char)p[t] > 0x20 && (unsigned char)p[t] < 0x7f) t++;
  if (t == t0 || t >= n || p[t] != ' ')
    return refuse(k, 400, p, n, "the request target must be printable ASCII without spaces");
  size_t plen = 0;
  while (t0 + plen < t && p[t0 + plen] != '?' && plen + 1 < sizeof k->h->path) plen++;
  memcpy(k->h->path, p + t0, plen);
  k->h->path[plen] = '\0';
  const char *v = p + t + 1;
  size_t vlen = n - t - 1;
  if (vlen == 8 && (memcmp(v, "HTTP/1.1", 8) == 0 || memcmp(v, "HTTP/1.0", 8) == 0)) return 0;
  if (vlen == 8 && memcmp(v, "HTTP/", 5) == 0 && v[5] >= '0' && v[5] <= '9' && v[6] == '.' &&
      v[7] >= '0' && v[7] <= '9')
    return refuse(k, 505, v, vlen, "only HTTP/1.0 and HTTP/1.1 are served");
  return refuse(k, 400, v, vlen, "the HTTP version must be HTTP/1.0 or HTTP/1.1");
}

static void trim(const char **v, size_t *n) {
  while (*n && (**v == ' ' || **v == '\t')) (*v)++, (*n)--;
  while (*n && ((*v)[*n - 1] == ' ' || (*v)[*n - 1] == '\t')) (*n)--;
}

static int check_length(checker *k, const char *v, size_t n) {
  if (++k->lengths > 1)
    return refuse(k, 400, v, n, "more than one Content-Length");
  if (n == 0 || n > 19) return refuse(k, 400, v, n, "Content-Length must be 1 to 19 digits");
  uint64_t x = 0;
  for (size_t i = 0; i < n; i++) {
    if (v[i] < '0' || v[i] > '9')
      return refuse(k, 400, v, n, "Content-Length must be 1 to 19 digits");
    x = x * 10 + (uint64_t)(v[i] - '0');
  }
  k->h->has_length = 1;
  k->h->content_length = x;
  return 0;
}

static int check_field(checker *k, const char *p, size_t n) {
  if (p[0] == ' ' || p[0] == '\t')
    return refuse(k, 400, p, n, "obsolete line folding is not accepted");
  size_t m = 0;
  while (m < n && http_head_tchar((unsigned char)p[m])) m++;
  if (m == 0 || m >= n || p[m] != ':')
    return refuse(k, 400, p, n, "a header name must be a token directly followed by ':'");
  const char *v = p + m + 1;
  size_t vlen = n - m - 1;
  for (size_t i = 0; i < vlen; i++) {
    unsigned char c = (unsigned char)v[i];
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return refuse(k, 400, p, m, "a header value must not hold control characters");
  }
  trim(&v, &vlen);
  if (m == 4 && strncasecmp(p, "Host", 4) == 0 && ++k->hosts > 1)
    return refuse(k, 400, p, n, "more than one Host");
  if (m == 14 && strncasecmp(p, "Content-Length", 14) == 0) return check_length(k, v, vlen);
  if (m == 17 && strncasecmp(p, "Transfer-Encoding", 17) == 0) {
    if (++k->encodings > 1 || vlen != 7 || strncasecmp(v, "chunked", 7) != 0)
      return refuse(k, 400, v, vlen, "the only Transfer-Encoding served is one \"chunked\"");
    k->h->chunked = 1;
  }
  return 0;
}

/* The framing as a whole: one way to find the body's end, and a Host. */
static int check_framing(checker *k, int http11) {
  if (k->h->chunked && k->h->has_length)
    return refuse(k, 400, "Content-Length", 14,
                  "Content-Length and Transfer-Encoding together frame the body two ways");
  if (k->h->chunked && !http11)
    return refuse(k, 400, "HTTP/1.0", 8, "Transfer-Encoding is not defined for HTTP/1.0");
  if (http11 && k->hosts == 0)
    return refuse(k, 400, "Host", 4, "an HTTP/1.1 request must have a Host header");
  return 0;
}

int http_head_check(const char *buf, size_t len, http_head *out, char *message,
                    size_t message_len) {
  memset(out, 0, sizeof *out);
  out->len = len;
  checker k = {out, message, message_len, 0, 0, 0};
  message[0] = '\0';
  size_t at = 0;
  int line = 0, http11 = 0;
  while (at + 2 <= len) {
    const char *p = buf + at;
    const char *nl = memchr(p, '\n', len - at);
    if (!nl || nl == p || nl[-1] != '\r' || memchr(p, '\r', (size_t)(nl - p) - 1))
      return refuse(&k, 400, p, nl ? (size_t)(nl - p) : len - at,
                    "every line must end in CRLF, with no bare CR or LF");
    size_t n = (size_t)(nl - p) - 1;
    at += n + 2;
    if (n == 0) break; /* the blank line */
    int status = line++ == 0 ? check_request_line(&k, p, n) : check_field(&k, p, n);
    if (status) return status;
    if (line == 1) http11 = memcmp(p + n - 3, "1.1", 3) == 0;
  }
  if (line == 0) return refuse(&k, 400, buf, len, "no request line");
  return check_framing(&k, http11);
}
