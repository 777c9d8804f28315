/*
** test_http_head: the strict request-head check (server/http_head.c), case
** by case: what it accepts, what it refuses and with which status, and the
** framing it reports (method, path, Content-Length, chunked).
*/
#include <string.h>

#include "check.h"
#include "http_head.h"

static int status_of(const char *text, http_head *h) {
  char msg[512];
  size_t n = strlen(text);
  size_t end = http_head_end(text, n);
  if (end == 0) return -1; /* incomplete */
  int st = http_head_check(text, end, h, msg, sizeof msg);
  if (st) CHECK_MSG(strlen(msg) > 10 && strstr(msg, "malformed request"), "message \"%s\"", msg);
  return st;
}

static void expect(const char *text, int status) {
  http_head h;
  int got = status_of(text, &h);
  CHECK_MSG(got == status, "\"%.60s\": %d, want %d", text, got, status);
}

#define H11 "GET / HTTP/1.1\r\nHost: x\r\n"
#define POST "POST /v1/jobs HTTP/1.1\r\nHost: x\r\n"

int main(void) {
  http_head h;
  CHECK_INT(status_of("POST /v1/packings?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 12\r\n\r\nbody", &h), 0);
  CHECK_STR(h.method, "POST");
  CHECK_STR(h.path, "/v1/packings");
  CHECK_INT(h.has_length, 1);
  CHECK_INT(h.content_length, 12);
  CHECK_INT(h.chunked, 0);
  CHECK_INT(h.len, strlen("POST /v1/packings?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 12\r\n\r\n"));
  CHECK_INT(status_of(POST "Transfer-Encoding: Chunked\r\n\r\n", &h), 0);
  CHECK_INT(h.chunked, 1);
  CHECK_INT(h.has_length, 0);
  CHECK_INT(status_of(POST "Content-Length:  99999999999 \r\n\r\n", &h), 0);
  CHECK_INT(h.content_length, 99999999999ULL);

  expect(H11 "\r\n", 0);
  expect("GET / HTTP/1.0\r\n\r\n", 0);                    /* 1.0 needs no Host */
  expect(H11 "X-Empty:\r\nX-Tab:\ta\tb\r\nX-8bit: \xc3\xa9\r\n\r\n", 0);
  expect(H11, -1);                                         /* no blank line yet */

  expect(POST "Content-Length: 4\r\nTransfer-Encoding: chunked\r\n\r\n", 400);
  expect(POST "Transfer-Encoding: chunked\r\nContent-Length: 4\r\n\r\n", 400);
  expect(POST "Content-Length: 4\r\nContent-Length: 5\r\n\r\n", 400);
  expect(POST "Content-Length: 4\r\ncontent-length: 4\r\n\r\n", 400);
  expect(POST "Content-Length: 4, 4\r\n\r\n", 400);
  expect(POST "Content-Length: -1\r\n\r\n", 400);
  expect(POST "Content-Length: +4\r\n\r\n", 400);
  expect(POST "Content-Length: \r\n\r\n", 400);
  expect(POST "Content-Length: 12345678901234567890\r\n\r\n", 400);
  expect(POST "Transfer-Encoding: gzip, chunked\r\n\r\n", 400);
  expect(POST "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n", 400);
  expect("POST / HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n", 400);
  expect("GET / HTTP/1.1\r\nHost : x\r\n\r\n", 400);
  expect("GET / HTTP/1.1\r\n Host: x\r\n\r\n", 400);
  expect(H11 "X-A: 1\r\n\tcontinued\r\n\r\n", 400);
  expect(H11 "X A: 1\r\n\r\n", 400);
  expect(H11 ": 1\r\n\r\n", 400);
  expect(H11 "X-A 1\r\n\r\n", 400);
  expect(H11 "X-(A): 1\r\n\r\n", 400);
  expect(H11 "X-A: a\x01" "b\r\n\r\n", 400);
  expect(H11 "X-A: a\rb\r\n\r\n", 400);
  expect("GET / HTTP/1.1\nHost: x\r\n\r\n", 400);
  expect("GET / HTTP/1.1\r\n\r\n", 400);                  /* no Host */
  expect(H11 "Host: y\r\n\r\n", 400);
  expect("GET  / HTTP/1.1\r\nHost: x\r\n\r\n", 400);
  expect("GET / x HTTP/1.1\r\nHost: x\r\n\r\n", 400);
  expect("GET / HTTP/1.1 \r\nHost: x\r\n\r\n", 400);
  expect("GET /\x7f HTTP/1.1\r\nHost: x\r\n\r\n", 400);
  expect("G(T / HTTP/1.1\r\nHost: x\r\n\r\n", 400);
  expect("GET / HTTPS/1.1\r\nHost: x\r\n\r\n", 400);
  expect("\r\nGET / HTTP/1.1\r\nHost: x\r\n\r\n", 400);
  expect("GET / HTTP/2.0\r\nHost: x\r\n\r\n", 505);
  expect("GET / HTTP/0.9\r\nHost: x\r\n\r\n", 505);
  return check_report("test_http_head");
}
