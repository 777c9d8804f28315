/*
** http: creepctl's HTTP transport, a thin layer over one libcurl handle.
**
** It knows nothing of the API: it sends a method, a path under the base URL
** and an optional JSON body, and hands back the status and the body.  The one
** distinction it makes is the one scripts need: "no answer" (connection
** refused, DNS, timeout, reset) versus "an answer", whatever its status.
** Downloads stream a 2xx body into a FILE and keep an error body in memory.
*/
#ifndef CTL_HTTP_H
#define CTL_HTTP_H

#include <stddef.h>
#include <stdio.h>

typedef struct ctl_http ctl_http;

typedef enum {
  CTL_HTTP_OK = 0,   /* a response arrived (any status) */
  CTL_HTTP_ECONNECT, /* no response: the daemon could not be reached */
  CTL_HTTP_ELOCAL    /* writing the download to the local file failed */
} ctl_http_rc;

typedef struct ctl_response {
  long status;
  char *body; /* NUL-terminated; for a 2xx download: NULL */
  size_t len;
  long long bytes_written; /* downloads: bytes streamed into the sink */
  long long content_length; /* -1 if the server sent none */
  char sha256[65];          /* downloads: X-Content-SHA256, "" if none */
  long long range_first;    /* downloads: a 206's first byte; -1: not a range */
  long long total_size;     /* downloads: a 206's or 416's file size; -1: none */
} ctl_response;

/* base_url: "http://host:port" or with a path prefix; trailing '/' ignored.
** Returns NULL only when libcurl cannot make a handle. */
ctl_http *ctl_http_new(const char *base_url);
void ctl_http_free(ctl_http *h);
/* Every later request carries "Authorization: Bearer token" (token copied;
** "" or NULL: none).  0, or -1 if it is too long. */
int ctl_http_set_token(ctl_http *h, const char *token);
/* https: trust the CA certificates in this PEM file (a self-signed
** server's own certificate) instead of the system's; NULL or "": the
** system's.  0, or -1 if the path is too long. */
int ctl_http_set_cacert(ctl_http *h, const char *path);
/* Every later request goes over this Unix socket (creepd --socket) instead
** of TCP; the URL's host is then ignored, the path is not.  NULL or "": TCP.
** 0, or -1 if the path is too long for a socket address. */
int ctl_http_set_socket(ctl_http *h, const char *path);
/* The socket path set, or "". */
const char *ctl_http_socket(const ctl_http *h);
const char *ctl_http_base(const ctl_http *h);

/* body may be NULL (no body); it is sent as application/json. */
ctl_http_rc ctl_http_request(ctl_http *h, const char *method, const char *path,
                             const char *body, size_t body_len,
                             ctl_response *resp, char *err, size_t errn);

/* GET path, streaming a 2xx body into sink (resp->body stays NULL); any
** other status's body is kept in resp->body for the error message. */
ctl_http_rc ctl_http_download(ctl_http *h, const char *path, FILE *sink,
                              ctl_response *resp, char *err, size_t errn);
/* The same from byte `from` on (Range: bytes=FROM-, to resume; 0: the
** whole file, no Range): a 206 appends to sink, a 200 means the server sent
** the whole file (the caller must start sink over: see resp->range_first). */
ctl_http_rc ctl_http_download_from(ctl_http *h, const char *path, long long from,
                                   FILE *sink, ctl_response *resp, char *err,
                                   size_t errn);

void ctl_response_free(ctl_response *resp);

#endif
