/*
** http: creepctl's HTTP transport over libcurl (see http.h).
*/
#include "http.h"

#include <curl/curl.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* A request that gets no byte for this long is treated as a dead daemon; a
** download may be long but never silent. */
#define CONNECT_TIMEOUT_S 5L
#define REQUEST_TIMEOUT_S 60L
#define LOW_SPEED_BYTES 1L
#define LOW_SPEED_TIME_S 60L
#define MAX_BODY_BYTES (64u << 20) /* a JSON answer beyond this is not ours */

struct ctl_http {
  CURL *curl;
  char base[1024];
  char url[2048];
  char token[256];
  char cacert[1024];
  char socket[108]; /* sun_path's size: a longer path cannot be bound */
};

typedef struct {
  char *data;
  size_t len, cap;
  int overflow;
} buffer;

typedef struct {
  CURL *curl;
  FILE *sink;
  buffer error_body;
  long long written;
  int sink_failed;
  ctl_response *resp; /* headers land here */
  long long from;     /* the Range asked for (0: none) */
  int restarted;      /* a 200 to a Range: the sink was emptied */
} download;

ctl_http *ctl_http_new(const char *base_url) {
  ctl_http *h = calloc(1, sizeof *h);
  if (!h) return NULL;
  h->curl = curl_easy_init();
  if (!h->curl) { free(h); return NULL; }
  snprintf(h->base, sizeof h->base, "%s", base_url);
  size_t n = strlen(h->base);
  while (n > 0 && h->base[n - 1] == '/') h->base[--n] = '\0';
  return h;
}

void ctl_http_free(ctl_http *h) {
  if (!h) return;
  memset(h->token, 0, sizeof h->token);
  curl_easy_cleanup(h->curl);
  free(h);
}

const char *ctl_http_base(const ctl_http *h) { return h->base; }

void ctl_response_free(ctl_response *resp) {
  if (!resp) return;
  free(resp->body);
  resp->body = NULL;
  resp->len = 0;
}

static int buffer_append(buffer *b, const char *data, size_t n) {
  if (b->len + n + 1 > MAX_BODY_BYTES) { b->overflow = 1; return -1; }
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n + 1) cap *= 2;
    char *p = realloc(b->data, cap);
    if (!p) return -1;
    b->data = p;
    b->cap = cap;
  }
  memcpy(b->data + b->len, data, n);
  b->len += n;
  b->data[b->len] = '\0';
  return 0;
}

static size_t on_body(char *data, size_t size, size_t nmemb, void *user) {
  size_t n = size * nmemb;
  return buffer_append(user, data, n) == 0 ? n : 0;
}

/* Decides per chunk where the body goes: the status is known by the time the
** first body byte arrives. */
static size_t on_download(char *data, size_t size, size_t nmemb, void *user) {
  download *d = user;
  size_t n = size * nmemb;
  long status = 0;
  curl_easy_getinfo(d->curl, CURLINFO_RESPONSE_CODE, &status);
  if (status < 200 || status >= 300)
    return buffer_append(&d->error_body, data, n) == 0 ? n : 0;
  /* A resume the server answered with the whole file: start the sink over. */
  if (d->from > 0 && status == 200 && !d->restarted) {
    d->restarted = 1;
    if (fflush(d->sink) != 0 || ftruncate(fileno(d->sink), 0) != 0 ||
        fseeko(d->sink, 0, SEEK_SET) != 0) {
      d->sink_failed = 1;
      return 0;
    }
  }
  if (fwrite(data, 1, n, d->sink) != n) { d->sink_failed = 1; return 0; }
  d->written += (long long)n;
  return n;
}

/* "Name: value\r\n" -> value (NUL-terminated in out) if the name matches. */
static int header_value(const char *line, size_t n, const char *name, char *out, size_t outn) {
  size_t k = strlen(name);
  if (n <= k + 1 || strncasecmp(line, name, k) != 0 || line[k] != ':') return 0;
  const char *v = line + k + 1, *end = line + n;
  while (v < end && (*v == ' ' || *v == '\t')) v++;
  while (end > v && (end[-1] == '\r' || end[-1] == '\n' || end[-1] == ' ')) end--;
  size_t len = (size_t)(end - v);
  if (len >= outn) return 0;
  memcpy(out, v, len);
  out[len] = '\0';
  return 1;
}

/* X-Content-SHA256, and Content-Range: "bytes FIRST-LAST/SIZE" or, in a 416,
** "bytes * / SIZE" without the spaces (the file's size). */
static size_t on_header(char *data, size_t size, size_t nmemb, void *user) {
  download *d = user;
  size_t n = size * nmemb;
  char v[128];
  if (header_value(data, n, "X-Content-SHA256", v, sizeof v) && strlen(v) == 64)
    memcpy(d->resp->sha256, v, 65);
  if (header_value(data, n, "Content-Range", v, sizeof v)) {
    long long first, last, total;
    if (sscanf(v, "bytes %lld-%lld/%lld", &first, &last, &total) == 3) {
      d->resp->range_first = first;
      d->resp->total_size = total;
    } else if (sscanf(v, "bytes */%lld", &total) == 1) {
      d->resp->total_size = total;
    }
  }
  return n;
}

static void set_url(ctl_http *h, const char *path) {
  snprintf(h->url, sizeof h->url, "%s%s", h->base, path);
  curl_easy_setopt(h->curl, CURLOPT_URL, h->url);
}

static void set_common(ctl_http *h, const char *path, char *curl_err) {
  curl_easy_reset(h->curl);
  set_url(h, path);
  curl_easy_setopt(h->curl, CURLOPT_ERRORBUFFER, curl_err);
  curl_easy_setopt(h->curl, CURLOPT_CONNECTTIMEOUT, CONNECT_TIMEOUT_S);
  curl_easy_setopt(h->curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(h->curl, CURLOPT_USERAGENT, "creepctl/0.1");
  curl_easy_setopt(h->curl, CURLOPT_PROTOCOLS_STR, "http,https");
  if (h->cacert[0]) curl_easy_setopt(h->curl, CURLOPT_CAINFO, h->cacert);
  if (h->socket[0]) curl_easy_setopt(h->curl, CURLOPT_UNIX_SOCKET_PATH, h->socket);
  if (h->token[0]) {
    curl_easy_setopt(h->curl, CURLOPT_HTTPAUTH, CURLAUTH_BEARER);
    curl_easy_setopt(h->curl, CURLOPT_XOAUTH2_BEARER, h->token);
  }
}

int ctl_http_set_cacert(ctl_http *h, const char *path) {
  if (!path) path = "";
  if (strlen(path) >= sizeof h->cacert) return -1;
  snprintf(h->cacert, sizeof h->cacert, "%s", path);
  return 0;
}

int ctl_http_set_socket(ctl_http *h, const char *path) {
  if (!path) path = "";
  if (strlen(path) >= sizeof h->socket) return -1;
  snprintf(h->socket, sizeof h->socket, "%s", path);
  return 0;
}

const char *ctl_http_socket(const ctl_http *h) { return h->socket; }

int ctl_http_set_token(ctl_http *h, const char *token) {
  if (!token) token = "";
  if (strlen(token) >= sizeof h->token) return -1;
  snprintf(h->token, sizeof h->token, "%s", token);
  return 0;
}

static ctl_http_rc transport_error(CURLcode rc, const char *curl_err,
                                   const ctl_http *h, char *err, size_t errn) {
  snprintf(err, errn, "cannot reach creepd at %s%s: %s", h->socket[0] ? "the socket " : "",
           h->socket[0] ? h->socket : h->base, curl_err[0] ? curl_err : curl_easy_strerror(rc));
  return CTL_HTTP_ECONNECT;
}

ctl_http_rc ctl_http_request(ctl_http *h, const char *method, const char *path,
                             const char *body, size_t body_len,
                             ctl_response *resp, char *err, size_t errn) {
  char curl_err[CURL_ERROR_SIZE] = "";
  buffer b = {0};
  struct curl_slist *headers = NULL;
  memset(resp, 0, sizeof *resp);
  resp->content_length = -1;
  set_common(h, path, curl_err);
  curl_easy_setopt(h->curl, CURLOPT_TIMEOUT, REQUEST_TIMEOUT_S);
  curl_easy_setopt(h->curl, CURLOPT_CUSTOMREQUEST, method);
  headers = curl_slist_append(headers, "Accept: application/json");
  if (body) {
    headers = curl_slist_append(headers, "Content-Type: application/json");
    curl_easy_setopt(h->curl, CURLOPT_POSTFIELDS, body);
    curl_easy_setopt(h->curl, CURLOPT_POSTFIELDSIZE_LARGE, (curl_off_t)body_len);
  }
  curl_easy_setopt(h->curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(h->curl, CURLOPT_WRITEFUNCTION, on_body);
  curl_easy_setopt(h->curl, CURLOPT_WRITEDATA, &b);
  CURLcode rc = curl_easy_perform(h->curl);
  curl_slist_free_all(headers);
  if (rc != CURLE_OK) {
    free(b.data);
    if (b.overflow) { snprintf(err, errn, "the server's answer exceeds %u MiB", MAX_BODY_BYTES >> 20); return CTL_HTTP_ELOCAL; }
    return transport_error(rc, curl_err, h, err, errn);
  }
  curl_easy_getinfo(h->curl, CURLINFO_RESPONSE_CODE, &resp->status);
  resp->body = b.data ? b.data : strdup("");
  resp->len = b.len;
  if (!resp->body) { snprintf(err, errn, "out of memory"); return CTL_HTTP_ELOCAL; }
  return CTL_HTTP_OK;
}

ctl_http_rc ctl_http_download(ctl_http *h, const char *path, FILE *sink,
                              ctl_response *resp, char *err, size_t errn) {
  return ctl_http_download_from(h, path, 0, sink, resp, err, errn);
}

ctl_http_rc ctl_http_download_from(ctl_http *h, const char *path, long long from,
                                   FILE *sink, ctl_response *resp, char *err,
                                   size_t errn) {
  char curl_err[CURL_ERROR_SIZE] = "", range[48];
  download d = {.curl = h->curl, .sink = sink, .resp = resp, .from = from};
  memset(resp, 0, sizeof *resp);
  resp->content_length = resp->range_first = resp->total_size = -1;
  set_common(h, path, curl_err);
  curl_easy_setopt(h->curl, CURLOPT_LOW_SPEED_LIMIT, LOW_SPEED_BYTES);
  curl_easy_setopt(h->curl, CURLOPT_LOW_SPEED_TIME, LOW_SPEED_TIME_S);
  curl_easy_setopt(h->curl, CURLOPT_WRITEFUNCTION, on_download);
  curl_easy_setopt(h->curl, CURLOPT_WRITEDATA, &d);
  curl_easy_setopt(h->curl, CURLOPT_HEADERFUNCTION, on_header);
  curl_easy_setopt(h->curl, CURLOPT_HEADERDATA, &d);
  if (from > 0) {
    snprintf(range, sizeof range, "%lld-", from);
    curl_easy_setopt(h->curl, CURLOPT_RANGE, range);
  }
  CURLcode rc = curl_easy_perform(h->curl);
  resp->bytes_written = d.written;
  if (rc != CURLE_OK) {
    free(d.error_body.data);
    if (d.sink_failed) { snprintf(err, errn, "writing the download failed"); return CTL_HTTP_ELOCAL; }
    return transport_error(rc, curl_err, h, err, errn);
  }
  curl_off_t cl = -1;
  curl_easy_getinfo(h->curl, CURLINFO_CONTENT_LENGTH_DOWNLOAD_T, &cl);
  curl_easy_getinfo(h->curl, CURLINFO_RESPONSE_CODE, &resp->status);
  resp->content_length = (long long)cl;
  if (resp->status < 200 || resp->status >= 300) {
    resp->body = d.error_body.data ? d.error_body.data : strdup("");
    resp->len = d.error_body.len;
  } else {
    free(d.error_body.data);
  }
  return CTL_HTTP_OK;
}
