/*
** fuzz_http: libFuzzer harness of the HTTP request path below
** libmicrohttpd: what http.c hands to api_handle (method, path, query
** arguments, Content-Type, the Authorization header resolved by
** auth_resolve, the body, or for POST /v1/packings the body as an upload
** file) and the answer, on a real store in a temporary data directory,
** with the production kinds.  No socket is opened and no worker runs.
**
** Input: "METHOD TARGET\n", header lines "Name: value\n", a blank line,
** then the body.  TARGET's query ("?k=v&k2") becomes the arguments.  The
** header value "Bearer admin" stands for the admin's real token, so that
** the fuzzer reaches the routes behind authentication.  With the header
** "Transfer-Encoding: chunked" the body is read first as the gate's relay
** reads it (server/http_chunked.c), in pieces of 1 to 8 bytes as the body's
** first byte says: a refusal is answered as the gate answers it, an
** unfinished body not at all, a finished one decoded is the request's body.
** Every answer must carry a status; an error answer the JSON error object.
*/
#include <jansson.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "api.h"
#include "http_chunked.h"
#include "http_errors.h"
#include "kinds.h"
#include "packings.h"
#include "store.h"
#include "token.h"
#include "users.h"

#define MAX_ARGS 16

static char admin_bearer[TOKEN_LEN + 8];
static char data_dir[64];

static void remove_dir(void) {
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", data_dir);
  if (system(cmd) != 0) {}
}

static int setup(void) {
  json_object_seed(1);
  kinds_init();
  snprintf(data_dir, sizeof data_dir, "/tmp/creepd-fuzz-http-%ld", (long)getpid());
  char cmd[160], err[512], db[128];
  snprintf(cmd, sizeof cmd, "mkdir -p %s/results", data_dir);
  if (system(cmd) != 0) return -1;
  atexit(remove_dir);
  snprintf(db, sizeof db, "%s/creepd.db", data_dir);
  if (store_open(db, 0, 0, err, sizeof err) < 0 || packings_init(data_dir, 100000) < 0)
    return -1;
  char token[TOKEN_LEN + 1];
  if (users_add("admin", 1, token) != 0) return -1;
  snprintf(admin_bearer, sizeof admin_bearer, "Bearer %s", token);
  static api_config cfg;
  cfg.data_dir = data_dir;
  cfg.max_body_bytes = 1u << 20;
  cfg.max_upload_bytes = 1u << 20;
  cfg.retry_after_s = 30;
  api_init(&cfg);
  return 0;
}

typedef struct parsed {
  char *method, *path, *content_type, *authorization;
  int chunked;
  api_query_arg args[MAX_ARGS];
  size_t nargs;
  const char *body;
  size_t body_len;
} parsed;

static void parse_query(char *q, parsed *p) {
  while (q && *q && p->nargs < MAX_ARGS) {
    char *next = strchr(q, '&');
    if (next) *next++ = '\0';
    char *eq = strchr(q, '=');
    if (eq) *eq++ = '\0';
    p->args[p->nargs++] = (api_query_arg){q, eq};
    q = next;
  }
}

/* Splits the input (copied to text, NUL-terminated) in place; 0 when it
** has a request line. */
static int parse(char *text, size_t len, parsed *p) {
  memset(p, 0, sizeof *p);
  char *nl = memchr(text, '\n', len);
  if (!nl) return -1;
  *nl = '\0';
  char *sp = strchr(text, ' ');
  if (!sp) return -1;
  *sp = '\0';
  p->method = text;
  p->path = sp + 1;
  char *q = strchr(p->path, '?');
  if (q) *q++ = '\0';
  parse_query(q, p);
  char *line = nl + 1, *end = text + len;
  while (line < end) {
    char *e = memchr(line, '\n', (size_t)(end - line));
    if (!e) e = end;
    *e = '\0';
    if (*line == '\0') {
      line = e + 1;
      break;
    }
    char *colon = strchr(line, ':');
    if (colon) {
      *colon = '\0';
      char *v = colon + 1;
      while (*v == ' ') v++;
      if (strcasecmp(line, "content-type") == 0) p->content_type = v;
      if (strcasecmp(line, "authorization") == 0) p->authorization = v;
      if (strcasecmp(line, "transfer-encoding") == 0) p->chunked = strcasecmp(v, "chunked") == 0;
    }
    line = e + 1;
  }
  p->body = line < end ? line : "";
  p->body_len = line < end ? (size_t)(end - line) : 0;
  return 0;
}

static void check_answer(const api_response *rs) {
  if (rs->status < 100 || rs->status > 599) abort();
  if (rs->status >= 400) {
    const json_t *e = json_object_get(rs->json, "error");
    if (!json_is_string(json_object_get(e, "code")) ||
        !json_is_string(json_object_get(e, "message")))
      abort(); /* every error is the JSON error object */
  }
}

/* Decodes p's chunked body in place, fed in pieces; 0 when it is whole,
** 1 when it is unfinished, -1 refused (*rs the gate's answer). */
static int dechunk(parsed *p, api_response *rs) {
  http_chunked c;
  http_chunked_init(&c, 256);
  char *out = (char *)p->body; /* decoded bytes never overtake the input */
  size_t at = 0, len = 0, piece = p->body_len ? 1 + (unsigned char)p->body[0] % 8 : 1;
  while (at < p->body_len && !http_chunked_done(&c) && !http_chunked_error(&c)) {
    size_t avail = p->body_len - at < piece ? p->body_len - at : piece;
    const char *d;
    size_t n;
    size_t used = http_chunked_next(&c, p->body + at, avail, 3, &d, &n);
    if (used > avail || n > used || (used == 0 && !http_chunked_error(&c))) abort();
    if (n) memmove(out + len, d, n);
    len += n;
    at += used;
  }
  if (http_chunked_error(&c)) {
    api_error(rs, 400, "malformed_request", NULL, "malformed chunked body: %s",
              http_chunked_error(&c));
    return -1;
  }
  p->body_len = len;
  return http_chunked_done(&c) ? 0 : 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int ready;
  if (!ready) {
    if (setup() < 0) abort();
    ready = 1;
  }
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  parsed p;
  int ok = parse(text, size, &p) == 0;
  api_response refused;
  api_response_init(&refused);
  int chunks = ok && p.chunked ? dechunk(&p, &refused) : 0;
  if (chunks < 0) check_answer(&refused);
  api_response_free(&refused);
  if (ok && chunks == 0) {
    const char *authz = p.authorization && strcmp(p.authorization, "Bearer admin") == 0
                            ? admin_bearer : p.authorization;
    user_info caller;
    api_request rq = {0};
    rq.method = p.method;
    rq.path = p.path;
    rq.content_type = p.content_type;
    rq.body = p.body;
    rq.body_len = p.body_len;
    rq.args = p.args;
    rq.nargs = p.nargs;
    rq.auth = auth_resolve(authz, &caller);
    rq.caller = rq.auth == AUTH_OK ? &caller : NULL;
    char upload[1400] = "";
    if (strcmp(p.method, "POST") == 0 && strcmp(p.path, "/v1/packings") == 0) {
      int fd = packings_upload_open(upload, sizeof upload);
      if (fd >= 0) {
        if (write(fd, p.body, p.body_len) != (ssize_t)p.body_len) upload[0] = '\0';
        close(fd);
      }
      rq.upload_path = upload[0] ? upload : NULL;
      rq.upload_len = p.body_len;
      rq.body = NULL;
    }
    api_response rs;
    api_response_init(&rs);
    api_handle(&rq, &rs);
    check_answer(&rs);
    api_response_free(&rs);
    if (upload[0]) unlink(upload);
  }
  free(text);
  return 0;
}
