/*
** test_http_chunked: the strict chunked-body reader (server/http_chunked.c),
** rule by rule.  Every body is read whole, split in two at every byte, one
** byte at a time and with tiny data pieces: the body decoded, the end found
** and the rule broken must be the same however the bytes arrive.
*/
#include <string.h>

#include "check.h"
#include "http_chunked.h"

#define TRAILER_MAX 64

typedef struct outcome {
  char body[256];
  size_t body_len;
  int done;
  size_t end;         /* bytes of the input that were the chunked body */
  const char *error;
} outcome;

/* Reads text fed as pieces of at most piece bytes after a first one of
** split bytes, data taken at most max_data at a time. */
static outcome read_as(const char *text, size_t n, size_t split, size_t piece, size_t max_data) {
  outcome o = {{0}, 0, 0, 0, NULL};
  http_chunked p;
  http_chunked_init(&p, TRAILER_MAX);
  size_t at = 0;
  while (at < n && !http_chunked_done(&p) && !http_chunked_error(&p)) {
    size_t avail = at < split ? split - at : piece;
    if (avail > n - at) avail = n - at;
    const char *data;
    size_t len;
    size_t used = http_chunked_next(&p, text + at, avail, max_data, &data, &len);
    CHECK_MSG(used <= avail && len <= used && len <= max_data, "used %zu of %zu", used, avail);
    CHECK_MSG(used > 0 || http_chunked_error(&p), "no progress at %zu", at);
    if (used == 0) break;
    if (len && o.body_len + len < sizeof o.body) {
      CHECK(data >= text + at && data + len <= text + at + used);
      memcpy(o.body + o.body_len, data, len);
      o.body_len += len;
    }
    at += used;
  }
  o.done = http_chunked_done(&p);
  o.end = at;
  o.error = http_chunked_error(&p);
  return o;
}

/* text decodes to body and ends after end bytes (0: all of them), however
** it is fed. */
static void good(const char *text, const char *body, size_t end) {
  size_t n = strlen(text);
  if (end == 0) end = n;
  for (size_t split = 0; split <= n; split++)
    for (size_t piece = 1; piece <= n; piece += piece < 3 ? 1 : n) {
      outcome o = read_as(text, n, split, piece, piece == 2 ? 1 : 1000);
      CHECK_MSG(o.done && !o.error && o.end == end && o.body_len == strlen(body) &&
                    memcmp(o.body, body, o.body_len) == 0,
                "\"%.40s\" split %zu piece %zu: done %d end %zu error %s body \"%.*s\"", text,
                split, piece, o.done, o.end, o.error ? o.error : "-", (int)o.body_len, o.body);
    }
}

/* text is refused with a rule containing words, however it is fed. */
static void bad(const char *text, const char *words) {
  size_t n = strlen(text);
  for (size_t split = 0; split <= n; split++)
    for (size_t piece = 1; piece <= n; piece += piece < 3 ? 1 : n) {
      outcome o = read_as(text, n, split, piece, piece == 2 ? 1 : 1000);
      CHECK_MSG(!o.done && o.error && strstr(o.error, words),
                "\"%.40s\" split %zu piece %zu: done %d error %s, want \"%s\"", text, split,
                piece, o.done, o.error ? o.error : "-", words);
    }
}

/* text is neither finished nor refused: more may come. */
static void incomplete(const char *text) {
  outcome o = read_as(text, strlen(text), 0, 1, 1000);
  CHECK_MSG(!o.done && !o.error, "\"%.40s\": done %d error %s", text, o.done,
            o.error ? o.error : "-");
}

static void announced(void) {
  http_chunked p;
  http_chunked_init(&p, TRAILER_MAX);
  const char *data;
  size_t len;
  const char *text = "1F4\r\nab";
  CHECK_INT(http_chunked_next(&p, text, 5, 1000, &data, &len), 5);
  CHECK_INT(len, 0);
  CHECK_INT(http_chunked_announced(&p), 500); /* before any data: an early 413 */
  CHECK_INT(http_chunked_next(&p, text + 5, 2, 1000, &data, &len), 2);
  CHECK_INT(len, 2);
  CHECK_INT(http_chunked_announced(&p), 498);
  CHECK_INT(http_chunked_next(&p, "", 0, 1000, &data, &len), 0);
}

int main(void) {
  good("0\r\n\r\n", "", 0);
  good("3\r\nabc\r\n0\r\n\r\n", "abc", 0);
  good("3\r\nabc\r\n2\r\nde\r\n0\r\n\r\n", "abcde", 0);
  good("a\r\n0123456789\r\n0\r\n\r\n", "0123456789", 0);
  good("A\r\n0123456789\r\n000\r\n\r\n", "0123456789", 0);
  good("0003\r\nabc\r\n0\r\n\r\n", "abc", 0);
  good("3\r\na\r\n\r\n0\r\n\r\n", "a\r\n", 0);                 /* CRLF is data */
  good("3;x\r\nabc\r\n0\r\n\r\n", "abc", 0);
  good("3;x=1;y=\"a b\\\"c\"\r\nabc\r\n0\r\n\r\n", "abc", 0);
  good("3 ; x = tok ;y\r\nabc\r\n0;last\r\n\r\n", "abc", 0);
  good("3;q=\"\"\r\nabc\r\n0\r\n\r\n", "abc", 0);
  good("2\r\nhi\r\n0\r\nX-Sum: 1\r\nX-Empty:\r\n\r\n", "hi", 0);
  good("0\r\n\r\nGET / HTTP/1.1\r\n", "", 5); /* what follows is not the body's */

  incomplete("");
  incomplete("3");
  incomplete("3\r\nab");
  incomplete("3\r\nabc\r\n0\r\n");
  incomplete("0\r\nX-A: 1\r\n");
  incomplete("3;x=\"open");

  bad("\r\n", "hexadecimal");
  bad("x\r\n", "hexadecimal");
  bad("3x\r\nabc\r\n0\r\n\r\n", "hexadecimal");
  bad("-3\r\n", "hexadecimal");
  bad("+3\r\n", "hexadecimal");
  bad(" 3\r\n", "hexadecimal");
  bad("0x3\r\n", "hexadecimal");
  bad("10000000000000000\r\n", "64 bits");
  bad("FFFFFFFFFFFFFFFFF\r\n", "64 bits");
  bad("3\nabc\r\n0\r\n\r\n", "bare LF");
  bad("3\r\rabc", "bare CR");
  bad("3 \r\nabc\r\n0\r\n\r\n", "whitespace");
  bad("3;x \r\nabc\r\n0\r\n\r\n", "whitespace");
  bad("3;x=1 \r\nabc\r\n0\r\n\r\n", "whitespace");
  bad("3\r\nabcd\r\n0\r\n\r\n", "followed by CRLF");
  bad("3\r\nabc0\r\n\r\n", "followed by CRLF");
  bad("3\r\nabc\n0\r\n\r\n", "followed by CRLF");
  bad("3\r\nabc\r0\r\n\r\n", "followed by CRLF");
  bad("3 x\r\n", "start with ';'");
  bad("3;\r\nabc", "name must be a token");
  bad("3;=1\r\n", "name must be a token");
  bad("3;(x)\r\n", "name must be a token");
  bad("3;x=\r\n", "token or a quoted string");
  bad("3;x=a,b\r\n", "token or a quoted string");
  bad("3;x=\"a\rb\"\r\n", "control characters");
  bad("0\r\n\x01", "only trailer fields");
  bad("0\r\n:x\r\n\r\n", "only trailer fields");
  bad("0\r\n\r\r\n", "end in CRLF after the last chunk");
  bad("0\r\nX-A 1\r\n\r\n", "directly followed by ':'");
  bad("0\r\nX-A : 1\r\n\r\n", "directly followed by ':'");
  bad("0\r\nX-A: 1\r\n folded\r\n\r\n", "folding");
  bad("0\r\nX-A: 1\x01\r\n\r\n", "control characters");
  bad("0\r\nX-A: 1\n\r\n", "control characters");
  bad("0\r\nX-A: 1\r\r\n", "end in CRLF");
  bad("0\r\nX-A: 1\r\nX-(B): 2\r\n\r\n", "name must be a token");
  bad("0\r\nX-Pad: 0123456789012345678901234567890123456789012345678901234567890\r\n\r\n",
      "at most max_header_bytes");

  char line[HTTP_CHUNK_LINE_MAX + 16];
  memset(line, '0', sizeof line);
  memcpy(line + sizeof line - 8, "3\r\nabc", 7);
  line[sizeof line - 1] = '\0';
  outcome o = read_as(line, strlen(line), 0, 1000, 1000);
  CHECK_MSG(o.error && strstr(o.error, "4096"), "a long chunk line: %s", o.error ? o.error : "-");
  announced();
  return check_report("test_http_chunked");
}
