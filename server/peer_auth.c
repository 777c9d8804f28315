/*
** peer_auth: SO_PEERCRED -> Unix name -> creepd user (see peer_auth.h).
*/
#include "peer_auth.h"

#include <errno.h>
#include <pwd.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "http_relay.h"
#include "log.h"

static int auto_users_g;

void peer_auth_init(int auto_users) { auto_users_g = auto_users; }

/* The login name of uid into name; 0, or -1 if it has none. */
static int unix_name(uid_t uid, char *name, size_t n) {
  struct passwd pw, *found = NULL;
  char buf[4096];
  if (getpwuid_r(uid, &pw, buf, sizeof buf, &found) != 0 || !found) return -1;
  snprintf(name, n, "%s", pw.pw_name);
  return 0;
}

/* The user named name, made if the config allows: 1 found, 0 not, -1. */
static int find_or_make(const char *name, user_info *out) {
  int found = users_find_by_name(name, out);
  if (found != 0 || !auto_users_g) return found;
  char token[TOKEN_LEN + 1]; /* nobody sees it: socket users need none */
  int rc = users_add(name, 0, token);
  memset(token, 0, sizeof token);
  if (rc < 0) return -1;
  if (rc == 0) log_info(0, "users: made %s, the Unix user on the local socket", name);
  return users_find_by_name(name, out);
}

auth_result peer_auth_resolve(int fd, user_info *out) {
  struct ucred cred;
  socklen_t len = sizeof cred;
  char name[USER_NAME_MAX + 8];
  if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) < 0) {
    log_warn(0, "http: SO_PEERCRED: %s", strerror(errno));
    return AUTH_ERROR;
  }
  /* A socketpair of this process: a relayed chunked request's
  ** (http_relay.h), whose peer is the daemon itself; the caller is the
  ** client the relay read SO_PEERCRED of, never the daemon's own user. */
  if (cred.pid == getpid() && relay_client_cred(fd, &cred) < 0) {
    log_warn(0, "http: a local-socket request from this process itself, not relayed: refused");
    return AUTH_BAD;
  }
  if (unix_name(cred.uid, name, sizeof name) < 0 || !users_name_valid(name)) return AUTH_BAD;
  int found = find_or_make(name, out);
  if (found < 0) return AUTH_ERROR;
  /* A revoked user stays refused here too, until a new token. */
  return found == 1 && out->has_token ? AUTH_OK : AUTH_BAD;
}

int peer_listen(const char *path) {
  struct sockaddr_un a = {.sun_family = AF_UNIX};
  if (strlen(path) >= sizeof a.sun_path) {
    log_error(0, "http: socket path too long: %s", path);
    return -1;
  }
  snprintf(a.sun_path, sizeof a.sun_path, "%s", path);
  struct stat st;
  if (lstat(path, &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      log_error(0, "http: %s exists and is not a socket; not replacing it", path);
      return -1;
    }
    unlink(path); /* a stale socket of an earlier run: the data dir's lock says none runs */
  }
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || bind(fd, (struct sockaddr *)&a, sizeof a) < 0 || chmod(path, 0666) < 0 ||
      listen(fd, 128) < 0) {
    log_error(0, "http: cannot listen on %s: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    return -1;
  }
  return fd;
}
