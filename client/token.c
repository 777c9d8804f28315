/*
** token: finding creepctl's bearer token (see token.h).
*/
#include "token.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Copies s without surrounding whitespace (a file ends with a newline). */
static int copy_trimmed(const char *s, size_t len, char *out, size_t n) {
  while (len > 0 && (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r')) { s++; len--; }
  while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t' || s[len - 1] == '\n' ||
                     s[len - 1] == '\r'))
    len--;
  if (len >= n) return -1;
  memcpy(out, s, len);
  out[len] = '\0';
  return 0;
}

/* The mode is checked on the open file, so that the file read is the file
** checked. */
static int read_file(const char *path, char *out, size_t n, char *err, size_t errn) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return 0;
    snprintf(err, errn, "cannot read the token file %s: %s", path, strerror(errno));
    return -1;
  }
  struct stat st;
  char buf[512];
  ssize_t got = -1;
  if (fstat(fd, &st) == 0 && (st.st_mode & (S_IRWXG | S_IRWXO))) {
    snprintf(err, errn, "refusing the token file %s: group or others may read it "
                        "(mode %03o); chmod 600 %s", path, (unsigned)(st.st_mode & 0777), path);
  } else {
    got = read(fd, buf, sizeof buf);
    if (got < 0) snprintf(err, errn, "cannot read the token file %s: %s", path, strerror(errno));
  }
  close(fd);
  if (got < 0) return -1;
  if (copy_trimmed(buf, (size_t)got, out, n) < 0) {
    snprintf(err, errn, "the token file %s does not hold a token", path);
    return -1;
  }
  return 0;
}

int ctl_token_find(const char *option, const char *env, const char *home,
                   char *out, size_t n, char *err, size_t errn) {
  out[0] = '\0';
  const char *given = option ? option : (env && *env) ? env : NULL;
  if (given) {
    if (copy_trimmed(given, strlen(given), out, n) == 0) return 0;
    snprintf(err, errn, "the token given is too long to be a token");
    return -1;
  }
  if (!home || !*home) return 0;
  char path[1024];
  snprintf(path, sizeof path, "%s/.config/creepd/token", home);
  return read_file(path, out, n, err, errn);
}
