/*
** tls: HTTPS for the TCP listener (docs/daemon.md, "TLS"): the certificate
** and key files (--tls-cert, --tls-key; PEM), read once at start and
** loaded into the gate's TLS server (http_tls.h), and the rule that a non-loopback address is served
** without TLS only with --insecure-http (and a warning).
*/
#ifndef CREEPD_TLS_H
#define CREEPD_TLS_H

#include "config.h"

typedef struct tls_files {
  char *cert, *key; /* PEM text, NUL-terminated; NULL without TLS */
} tls_files;

/* Checks the settings and reads the files: 0 (files->cert NULL when TLS is
** off), or -1 (logged: one file without the other, unreadable files, no
** certificate and key that GnuTLS cannot use together, plain HTTP on a
** non-loopback address). */
int tls_prepare(const creepd_config *cfg, tls_files *files);
/* Wipes and frees what tls_prepare read. */
void tls_free(tls_files *files);
/* 1 if the IPv4 or IPv6 literal addr is a loopback address. */
int tls_is_loopback(const char *addr);

#endif
