/*
** http_tls: GnuTLS sessions for the gate (see http_tls.h).
*/
#include "http_tls.h"

#include <errno.h>
#include <gnutls/gnutls.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"

struct tls_conn {
  gnutls_session_t session;
  int established;  /* handshake done: a close_notify makes sense */
};

static gnutls_certificate_credentials_t creds_g;
static gnutls_priority_t priority_g;

int tls_gate_init(const char *cert_pem, const char *key_pem) {
  gnutls_datum_t cert = {(unsigned char *)cert_pem, (unsigned)strlen(cert_pem)};
  gnutls_datum_t key = {(unsigned char *)key_pem, (unsigned)strlen(key_pem)};
  int rc = gnutls_certificate_allocate_credentials(&creds_g);
  if (rc == GNUTLS_E_SUCCESS)
    rc = gnutls_certificate_set_x509_key_mem(creds_g, &cert, &key, GNUTLS_X509_FMT_PEM);
  if (rc == GNUTLS_E_SUCCESS) rc = gnutls_priority_init(&priority_g, NULL, NULL);
  if (rc != GNUTLS_E_SUCCESS) {
    log_error(0, "tls: the certificate and key cannot be used: %s", gnutls_strerror(rc));
    tls_gate_free();
    return -1;
  }
  return 0;
}

void tls_gate_free(void) {
  if (priority_g) gnutls_priority_deinit(priority_g);
  if (creds_g) gnutls_certificate_free_credentials(creds_g);
  priority_g = NULL;
  creds_g = NULL;
}

tls_conn *tls_conn_new(int fd) {
  if (!creds_g) return NULL;
  tls_conn *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  int rc = gnutls_init(&t->session, GNUTLS_SERVER | GNUTLS_NONBLOCK | GNUTLS_NO_SIGNAL);
  if (rc == GNUTLS_E_SUCCESS) rc = gnutls_priority_set(t->session, priority_g);
  if (rc == GNUTLS_E_SUCCESS)
    rc = gnutls_credentials_set(t->session, GNUTLS_CRD_CERTIFICATE, creds_g);
  if (rc != GNUTLS_E_SUCCESS) {
    log_warn(0, "tls: cannot start a session: %s", gnutls_strerror(rc));
    if (t->session) gnutls_deinit(t->session);
    free(t);
    return NULL;
  }
  gnutls_transport_set_int(t->session, fd);
  return t;
}

int tls_conn_handshake(tls_conn *t) {
  for (;;) {
    int rc = gnutls_handshake(t->session);
    if (rc == GNUTLS_E_SUCCESS) return t->established = 1;
    if (rc == GNUTLS_E_AGAIN) return 0;
    if (rc == GNUTLS_E_INTERRUPTED || (rc < 0 && !gnutls_error_is_fatal(rc))) continue;
    log_debug(0, "tls: handshake failed: %s", gnutls_strerror(rc));
    return -1;
  }
}

int tls_conn_wants_write(const tls_conn *t) {
  return gnutls_record_get_direction(t->session) == 1;
}

/* A GnuTLS result as recv/send give theirs. */
static ssize_t as_errno(ssize_t rc) {
  if (rc >= 0) return rc;
  errno = rc == GNUTLS_E_AGAIN ? EAGAIN : rc == GNUTLS_E_INTERRUPTED ? EINTR : ECONNRESET;
  if (errno == ECONNRESET && rc != GNUTLS_E_PREMATURE_TERMINATION)
    log_debug(0, "tls: %s", gnutls_strerror((int)rc));
  return -1;
}

ssize_t tls_conn_recv(tls_conn *t, void *buf, size_t len) {
  ssize_t rc = gnutls_record_recv(t->session, buf, len);
  /* A renegotiation or a post-handshake message is not served: the
  ** connection carries one request. */
  if (rc == GNUTLS_E_REHANDSHAKE) rc = GNUTLS_E_UNEXPECTED_PACKET;
  return as_errno(rc);
}

ssize_t tls_conn_send(tls_conn *t, const void *buf, size_t len) {
  return as_errno(gnutls_record_send(t->session, buf, len));
}

void tls_conn_end(tls_conn *t) {
  if (!t) return;
  if (t->established) gnutls_bye(t->session, GNUTLS_SHUT_WR); /* best effort: never waits */
  gnutls_deinit(t->session);
  free(t);
}
