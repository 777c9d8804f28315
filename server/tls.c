/*
** tls: certificate files and the plain-HTTP rule (see tls.h).
*/
#include "tls.h"

#include <arpa/inet.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "http_tls.h"
#include "log.h"

#define PEM_MAX (1 << 20)

int tls_is_loopback(const char *addr) {
  struct in_addr v4;
  struct in6_addr v6;
  if (inet_pton(AF_INET, addr, &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  return inet_pton(AF_INET6, addr, &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

/* A whole PEM file, NUL-terminated; NULL (logged) on error. */
static char *read_pem(const char *what, const char *path) {
  FILE *f = fopen(path, "rb");
  char *text = f ? malloc(PEM_MAX + 1) : NULL;
  size_t n = text ? fread(text, 1, PEM_MAX + 1, f) : 0;
  int bad = !text || ferror(f) || n == 0 || n > PEM_MAX;
  if (bad) log_error(0, "tls: cannot read the %s %s: %s", what, path,
                     !f ? strerror(errno) : n > PEM_MAX ? "larger than 1 MiB" : "empty or unreadable");
  if (f) fclose(f);
  if (bad) {
    free(text);
    return NULL;
  }
  text[n] = '\0';
  return text;
}

/* Plain HTTP: loopback only, unless insecure_http. */
static int plain_allowed(const creepd_config *cfg) {
  if (tls_is_loopback(cfg->listen)) return 0;
  if (!cfg->insecure_http) {
    log_error(0, "tls: refusing to serve plain HTTP on %s, which is not a loopback address: "
                 "tokens would cross the network in clear; give --tls-cert and --tls-key, "
                 "or --insecure-http to do it anyway", cfg->listen);
    return -1;
  }
  log_warn(0, "tls: serving plain HTTP on %s (--insecure-http): tokens and results cross "
              "the network unencrypted", cfg->listen);
  return 0;
}

/* Every interface: the API, and its token check, face whatever network
** reaches the host; worth a line in the log whatever else is set. */
static void warn_wildcard(const char *addr) {
  struct in_addr v4;
  struct in6_addr v6;
  int any = (inet_pton(AF_INET, addr, &v4) == 1 && v4.s_addr == htonl(INADDR_ANY)) ||
            (inet_pton(AF_INET6, addr, &v6) == 1 && IN6_IS_ADDR_UNSPECIFIED(&v6));
  if (any)
    log_warn(0, "listening on every interface (%s): anyone who can reach this host can "
                "call the API; listen on one address or firewall the port if that is not "
                "meant", addr);
}

int tls_prepare(const creepd_config *cfg, tls_files *files) {
  files->cert = files->key = NULL;
  warn_wildcard(cfg->listen);
  int have_cert = cfg->tls_cert[0] != '\0', have_key = cfg->tls_key[0] != '\0';
  if (have_cert != have_key) {
    log_error(0, "tls: --tls-cert and --tls-key go together");
    return -1;
  }
  if (!have_cert) return plain_allowed(cfg);
  files->cert = read_pem("certificate", cfg->tls_cert);
  files->key = files->cert ? read_pem("key", cfg->tls_key) : NULL;
  if (!files->key || tls_gate_init(files->cert, files->key) < 0) {
    tls_free(files);
    return -1;
  }
  return 0;
}

void tls_free(tls_files *files) {
  tls_gate_free();
  if (files->key) memset(files->key, 0, strlen(files->key));
  free(files->cert);
  free(files->key);
  files->cert = files->key = NULL;
}
