/*
** user_admin: `creepd user ...` and the first start's admin (see
** user_admin.h).  The command opens the data directory's database as the
** daemon does (migrating it if needed) but takes no lock: SQLite's WAL and
** busy timeout let it write beside a running daemon, which sees a new or
** revoked token at its next request.  A token is printed once, on stdout
** alone, and never logged.
*/
#include "user_admin.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config.h"
#include "datadir.h"
#include "log.h"
#include "store.h"
#include "timeutil.h"
#include "users.h"

#define ADMIN_NAME "admin"
#define ADMIN_TOKEN_FILE "admin.token"

static int usage(void) {
  fprintf(stderr,
          "usage: creepd user [--data-dir DIR] [--config FILE] COMMAND\n"
          "  add NAME [--admin]   a new user; prints its token (shown once)\n"
          "  list                 every user: name, admin, token or revoked, created\n"
          "  revoke NAME          the user's token stops working\n"
          "  token NAME           a new token for the user (the old one stops working)\n"
          "  set NAME KEY=VALUE.. the user's own limits, over the config's: queued_jobs,\n"
          "                       stored_bytes, submissions_per_minute (0: none;\n"
          "                       \"default\": the config's again)\n");
  return 2;
}

#define MAX_SETTINGS 8

typedef struct user_args {
  creepd_config cfg;
  const char *command, *name;
  const char *settings[MAX_SETTINGS]; /* set: KEY=VALUE words */
  int n_settings;
  int admin;
} user_args;

/* Reads the options and the words; -1 on a usage error (printed). */
static int parse(int argc, char **argv, user_args *a) {
  char err[1024];
  memset(a, 0, sizeof *a);
  config_defaults(&a->cfg);
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    int has_value = i + 1 < argc;
    if (strcmp(arg, "--admin") == 0) {
      a->admin = 1;
    } else if ((strcmp(arg, "--data-dir") == 0 || strcmp(arg, "--config") == 0) && has_value) {
      const char *v = argv[++i];
      int rc = arg[2] == 'd' ? config_set(&a->cfg, "data_dir", v, err, sizeof err)
                             : config_load_file(&a->cfg, v, err, sizeof err);
      if (rc < 0) {
        fprintf(stderr, "creepd user: %s\n", err);
        return -1;
      }
    } else if (arg[0] == '-') {
      fprintf(stderr, "creepd user: unknown option %s\n", arg);
      return -1;
    } else if (!a->command) {
      a->command = arg;
    } else if (!a->name) {
      a->name = arg;
    } else if (strcmp(a->command, "set") == 0 && a->n_settings < MAX_SETTINGS) {
      a->settings[a->n_settings++] = arg;
    } else {
      return -1;
    }
  }
  return a->command ? 0 : -1;
}

static int print_token(const char *what, const char *name, const char *token) {
  fprintf(stderr, "creepd user: %s %s; its token (shown only now):\n", what, name);
  printf("%s\n", token);
  return fflush(stdout) == 0 ? 0 : 1;
}

/* "queued_jobs=5 stored_bytes=0", the user's overrides; "-" if none. */
static int limits_text(int64_t id, char *out, size_t n) {
  int have[QUOTA_COUNT];
  int64_t value[QUOTA_COUNT];
  if (store_user_limits(id, have, value) < 0) return -1;
  size_t used = 0;
  out[0] = '\0';
  for (int k = 0; k < QUOTA_COUNT; k++)
    if (have[k] && used < n)
      used += (size_t)snprintf(out + used, n - used, "%s%s=%lld", used ? " " : "",
                               quota_name((quota_kind)k), (long long)value[k]);
  if (!out[0]) snprintf(out, n, "-");
  return 0;
}

static int cmd_list(void) {
  user_info *u;
  size_t n;
  if (users_list(&u, &n) < 0) return 1;
  printf("%-32s %-5s %-7s %-25s %s\n", "NAME", "ADMIN", "TOKEN", "CREATED", "LIMITS");
  int rc = 0;
  for (size_t i = 0; i < n && rc == 0; i++) {
    char when[32], limits[160];
    time_format_rfc3339(u[i].created_at_ms, when);
    rc = limits_text(u[i].id, limits, sizeof limits);
    printf("%-32s %-5s %-7s %-25s %s\n", u[i].name, u[i].admin ? "yes" : "no",
           u[i].has_token ? "active" : "revoked", when, limits);
  }
  free(u);
  return rc == 0 ? 0 : 1;
}

/* Reads "KEY=VALUE": 0 with *k and *value (-1: "default"), or -1 (printed). */
static int parse_setting(const char *word, quota_kind *k, int64_t *value) {
  const char *eq = strchr(word, '=');
  char key[64];
  size_t n = eq ? (size_t)(eq - word) : 0;
  if (!eq || n >= sizeof key) {
    fprintf(stderr, "creepd user set: expected KEY=VALUE, got \"%s\"\n", word);
    return -1;
  }
  memcpy(key, word, n);
  key[n] = '\0';
  int kind = quota_parse(key);
  char *end;
  errno = 0;
  long long v = strcmp(eq + 1, "default") == 0 ? -1 : strtoll(eq + 1, &end, 10);
  int bad_value = v >= 0 && (errno || end == eq + 1 || *end);
  if (kind < 0 || bad_value || v < -1) {
    fprintf(stderr, "creepd user set: %s: the keys are queued_jobs, stored_bytes and "
                    "submissions_per_minute, each a count >= 0 (0: no limit) or \"default\"\n",
            word);
    return -1;
  }
  *k = (quota_kind)kind;
  *value = v;
  return 0;
}

static int cmd_set(const user_args *a) {
  user_info u;
  int found = users_find_by_name(a->name, &u);
  if (found <= 0) {
    if (found == 0) fprintf(stderr, "creepd user: no user %s\n", a->name);
    return 1;
  }
  for (int i = 0; i < a->n_settings; i++) {
    quota_kind k;
    int64_t v;
    if (parse_setting(a->settings[i], &k, &v) < 0) return 2;
    if (store_user_limit_set(u.id, k, v) < 0) return 1;
    if (v < 0) fprintf(stderr, "creepd user: %s: %s is the config's again\n", a->name, quota_name(k));
    else fprintf(stderr, "creepd user: %s: %s = %lld\n", a->name, quota_name(k), (long long)v);
  }
  return 0;
}

/* add, revoke, token: the command's outcome as an exit status. */
static int cmd_named(const user_args *a) {
  char token[TOKEN_LEN + 1];
  int rc;
  if (strcmp(a->command, "add") == 0) {
    rc = users_add(a->name, a->admin, token);
    if (rc == 1) fprintf(stderr, "creepd user: a user %s exists already\n", a->name);
    if (rc == 0) rc = print_token(a->admin ? "added the admin" : "added the user", a->name, token);
  } else if (strcmp(a->command, "token") == 0) {
    rc = users_new_token(a->name, token);
    if (rc == 0) rc = print_token("a new token for", a->name, token);
  } else {
    rc = users_revoke(a->name);
    if (rc == 0) fprintf(stderr, "creepd user: revoked the token of %s\n", a->name);
  }
  if (rc == 1 && strcmp(a->command, "add") != 0)
    fprintf(stderr, "creepd user: no user %s\n", a->name);
  memset(token, 0, sizeof token);
  return rc == 0 ? 0 : 1;
}

int user_admin_main(int argc, char **argv) {
  user_args a;
  if (parse(argc, argv, &a) < 0) return usage();
  umask((mode_t)a.cfg.umask); /* a database it creates is the daemon's (0640) */
  int is_list = strcmp(a.command, "list") == 0;
  int is_set = strcmp(a.command, "set") == 0;
  int named = strcmp(a.command, "add") == 0 || strcmp(a.command, "revoke") == 0 ||
              strcmp(a.command, "token") == 0 || is_set;
  if ((!is_list && !named) || (named != (a.name != NULL)) ||
      (a.admin && strcmp(a.command, "add") != 0) || (is_set && a.n_settings == 0))
    return usage();
  if (named && !users_name_valid(a.name)) {
    fprintf(stderr, "creepd user: \"%s\" is not a user name (a-z, 0-9, _ and -, "
                    "at most %d, not starting with a digit or -)\n", a.name, USER_NAME_MAX);
    return 2;
  }
  log_set_level(LOG_WARN); /* the migrations' notes are the daemon's to say */
  if (datadir_open_store(a.cfg.data_dir, a.cfg.db_sync_full, strcmp(a.command, "add") == 0,
                         "creepd user") < 0)
    return 1;
  int rc = is_list ? cmd_list() : is_set ? cmd_set(&a) : cmd_named(&a);
  store_close();
  return rc;
}

/* ---- the first start ----------------------------------------------- */

/* DATA_DIR/admin.token holds the token and a newline, mode 0600 whatever
** the umask or an older file's mode. */
static int write_token_file(const char *path, const char *token) {
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) return -1;
  char line[TOKEN_LEN + 2];
  int n = snprintf(line, sizeof line, "%s\n", token);
  int ok = fchmod(fd, 0600) == 0 && write(fd, line, (size_t)n) == n && fsync(fd) == 0;
  memset(line, 0, sizeof line);
  int saved = errno;
  if (close(fd) < 0) ok = 0;
  errno = saved;
  return ok ? 0 : -1;
}

static int make_first_admin(const char *data_dir) {
  char token[TOKEN_LEN + 1], path[1200];
  if (users_add(ADMIN_NAME, 1, token) != 0) {
    log_error(0, "users: cannot make the first admin");
    return -1;
  }
  snprintf(path, sizeof path, "%s/%s", data_dir, ADMIN_TOKEN_FILE);
  int rc = write_token_file(path, token);
  memset(token, 0, sizeof token);
  if (rc < 0) {
    log_error(0, "users: made the admin \"%s\" but cannot write its token to %s: %s; "
                 "make a new one with: creepd user token %s", ADMIN_NAME, path,
              strerror(errno), ADMIN_NAME);
    return -1;
  }
  log_info(0, "users: no users existed; made the admin \"%s\", its token is in %s "
              "(mode 0600)", ADMIN_NAME, path);
  return 0;
}

int user_admin_bootstrap(const char *data_dir) {
  int64_t n;
  if (users_count(&n) < 0) return -1;
  if (n == 0 && make_first_admin(data_dir) < 0) return -1;
  int adopted = users_adopt_orphans();
  if (adopted < 0) return -1;
  if (adopted > 0)
    log_info(0, "users: %d job(s) and packing(s) from before users existed now belong "
                "to the first admin", adopted);
  return 0;
}
