/*
** path_scrub: server paths out of messages (see path_scrub.h).
*/
#include "path_scrub.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static char data_dir_g[1024];

void path_scrub_set_data_dir(const char *data_dir) {
  snprintf(data_dir_g, sizeof data_dir_g, "%s", data_dir ? data_dir : "");
  size_t n = strlen(data_dir_g);
  while (n > 1 && data_dir_g[n - 1] == '/') data_dir_g[--n] = '\0';
}

/* A path starts at a '/' that begins a word (not inside "a/b" or a URL's
** "//host"). */
static int starts_path(const char *text, const char *p) {
  if (*p != '/' || p[1] == '/' || p[1] == ' ' || p[1] == '\0') return 0;
  if (p == text) return 1;
  return strchr(" \t\"'(=:,[<", p[-1]) != NULL;
}

static int path_char(char c) {
  return c && !strchr(" \t\"'),;]>\n", c);
}

static int is_route(const char *p) {
  return strncmp(p, "/v1/", 4) == 0 || strncmp(p, "/v1 ", 4) == 0 ||
         strncmp(p, "/metrics", 8) == 0;
}

/* A server path has two components or more and its first is a directory
** here ("/tmp/x/y", "/usr/bin/lmp"); "/packing" or "/final/z_m" in a
** message name HDF5 groups, which are kept. */
static int server_path(const char *p, const char *end) {
  const char *slash = memchr(p + 1, '/', (size_t)(end - p - 1));
  if (!slash || slash + 1 >= end) return 0;
  char top[256];
  size_t n = (size_t)(slash - p);
  if (n >= sizeof top) return 1;
  memcpy(top, p, n);
  top[n] = '\0';
  struct stat st;
  return stat(top, &st) == 0 && S_ISDIR(st.st_mode);
}

void path_scrub(const char *text, char *out, size_t out_size) {
  size_t used = 0, dlen = strlen(data_dir_g);
  const char *p = text ? text : "";
  if (out_size == 0) return;
  while (*p && used + 1 < out_size) {
    if (!starts_path(text, p) || is_route(p)) {
      out[used++] = *p++;
      continue;
    }
    const char *end = p;
    while (path_char(*end)) end++;
    const char *keep;
    if (dlen > 1 && strncmp(p, data_dir_g, dlen) == 0 && p[dlen] == '/') {
      keep = p + dlen + 1;                   /* relative to the data directory */
    } else if (!server_path(p, end)) {
      keep = p;                              /* kept whole */
    } else {
      keep = p;                              /* the last component */
      for (const char *q = p; q < end; q++)
        if (*q == '/' && q + 1 < end) keep = q + 1;
    }
    size_t n = (size_t)(end - keep);
    if (n > out_size - 1 - used) n = out_size - 1 - used;
    memcpy(out + used, keep, n);
    used += n;
    p = end;
  }
  out[used] = '\0';
}
