/*
** config: defaults, "key = value" files and flags (see config.h).
*/
#include "config.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "log.h"
#include "suggest.h"

void config_defaults(creepd_config *c) {
  memset(c, 0, sizeof *c);
  snprintf(c->listen, sizeof c->listen, "127.0.0.1");
  c->port = 8080;
  snprintf(c->data_dir, sizeof c->data_dir, "./var");
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  c->workers = n > 0 ? (int)n : 1;
  c->log_level = LOG_INFO;
  c->http_threads = 4;
  c->max_body_bytes = 4u << 20;
  c->connection_timeout_s = 30;
  c->connection_limit = 1000;
  c->per_ip_connection_limit = 128;
  c->connection_memory_limit_bytes = 128u << 10;
  c->threads_per_job = 1;
  c->worker_nice = 10;
  c->db_sync_full = 0;
  c->shutdown_grace_s = 5.0;
  c->max_attempts = 3;
  c->max_queued_jobs = 1000000;
  c->retry_after_s = 30;
  c->retain_check_interval_s = 3600;
  c->progress_interval_ms = 250;
  c->event_keepalive_s = 15.0;
  c->max_event_streams = 64;
  c->max_event_streams_per_user = 8;
  c->event_stream_lifetime_s = 3600.0;
  c->checkpoint_interval_s = 300.0;
  c->max_upload_bytes = 64u << 20;
  c->headers_timeout_s = 10;
  c->body_timeout_s = 300;
  c->max_header_bytes = 16u << 10;
  c->max_concurrent_uploads = 4;
  c->packing_read_max_bytes = 1024u << 20;
  c->packing_read_timeout_s = 30;
  c->min_free_bytes = 256u << 20;
  c->umask = 027;
  /* The same defaults as the kind's own (engine/sweep/sweep_limits.c). */
  c->sweep_max_grain_steps = 1e13;
  c->sweep_max_grains = 5000000;
  c->sweep_max_angle_runs = 256;
  c->sweep_max_threads_per_angle = 64;
  c->sweep_max_mpi_ranks = c->workers;
  snprintf(c->lammps_command, sizeof c->lammps_command, "lmp");
  snprintf(c->mpirun_command, sizeof c->mpirun_command, "mpirun");
  /* The same defaults as the kind's own (engine/landscape/landscape_limits.c). */
  c->landscape_max_cell_steps = 1e13;
  c->landscape_max_result_json_bytes = 64.0 * 1024 * 1024;
  c->landscape_max_result_h5_bytes = 1024.0 * 1024 * 1024;
}

static int parse_long(const char *v, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  long x = strtol(v, &end, 10);
  if (errno || end == v || *end || x < lo || x > hi) return -1;
  *out = x;
  return 0;
}

static int parse_double(const char *v, double lo, double hi, double *out) {
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  if (errno || end == v || *end || !(x >= lo && x <= hi)) return -1;
  *out = x;
  return 0;
}

/* An octal umask that keeps files 0640 or stricter. */
static int parse_umask(const char *v, int *out) {
  char *end;
  errno = 0;
  long x = strtol(v, &end, 8);
  if (errno || end == v || *end || x < 0 || x > 0777 || (x & 027) != 027) return -1;
  *out = (int)x;
  return 0;
}

/* T_STR must be non-empty; T_STR0 may be empty ("key =" clears it). */
typedef enum { T_INT, T_SIZE, T_DOUBLE, T_STR, T_STR0, T_LEVEL, T_SYNC, T_UMASK } key_type;

typedef struct key_def {
  const char *name;
  key_type type;
  size_t offset;
  double lo, hi; /* numeric range; for T_STR: buffer size in hi */
} key_def;

#define OFF(f) offsetof(creepd_config, f)
static const key_def keys[] = {
    {"listen", T_STR, OFF(listen), 0, sizeof(((creepd_config *)0)->listen)},
    {"port", T_INT, OFF(port), 0, 65535},
    {"data_dir", T_STR, OFF(data_dir), 0, sizeof(((creepd_config *)0)->data_dir)},
    {"workers", T_INT, OFF(workers), 1, 1024},
    {"log_level", T_LEVEL, OFF(log_level), 0, 0},
    {"http_threads", T_INT, OFF(http_threads), 1, 64},
    {"max_body_bytes", T_SIZE, OFF(max_body_bytes), 1024, 1073741824.0},
    {"connection_timeout_s", T_INT, OFF(connection_timeout_s), 1, 86400},
    {"connection_limit", T_INT, OFF(connection_limit), 4, 100000},
    {"per_ip_connection_limit", T_INT, OFF(per_ip_connection_limit), 1, 100000},
    {"connection_memory_limit_bytes", T_SIZE, OFF(connection_memory_limit_bytes), 16384, 67108864.0},
    {"threads_per_job", T_INT, OFF(threads_per_job), 1, 1024},
    {"worker_nice", T_INT, OFF(worker_nice), 0, 19},
    {"db_synchronous", T_SYNC, OFF(db_sync_full), 0, 0},
    {"shutdown_grace_s", T_DOUBLE, OFF(shutdown_grace_s), 0, 3600},
    {"max_attempts", T_INT, OFF(max_attempts), 1, 1000},
    {"user_max_running_slots", T_INT, OFF(user_max_running_slots), 0, 100000},
    {"user_max_queued_jobs", T_INT, OFF(user_max_queued_jobs), 0, 100000000},
    {"user_max_stored_bytes", T_SIZE, OFF(user_max_stored_bytes), 0, 1e18},
    {"user_max_submissions_per_minute", T_INT, OFF(user_max_submissions_per_minute), 0, 1000000},
    {"max_queued_jobs", T_INT, OFF(max_queued_jobs), 0, 100000000},
    {"retry_after_s", T_INT, OFF(retry_after_s), 1, 86400},
    {"tls_cert", T_STR0, OFF(tls_cert), 0, sizeof(((creepd_config *)0)->tls_cert)},
    {"tls_key", T_STR0, OFF(tls_key), 0, sizeof(((creepd_config *)0)->tls_key)},
    {"insecure_http", T_INT, OFF(insecure_http), 0, 1},
    {"socket_path", T_STR0, OFF(socket_path), 0, sizeof(((creepd_config *)0)->socket_path)},
    {"socket_auto_users", T_INT, OFF(socket_auto_users), 0, 1},
    {"retain_days", T_DOUBLE, OFF(retain_days), 0, 1e6},
    {"retain_check_interval_s", T_DOUBLE, OFF(retain_check_interval_s), 0.1, 86400},
    {"progress_interval_ms", T_INT, OFF(progress_interval_ms), 10, 60000},
    {"event_keepalive_s", T_DOUBLE, OFF(event_keepalive_s), 0.1, 3600},
    {"max_event_streams", T_INT, OFF(max_event_streams), 1, 100000},
    {"max_event_streams_per_user", T_INT, OFF(max_event_streams_per_user), 1, 100000},
    {"event_stream_lifetime_s", T_DOUBLE, OFF(event_stream_lifetime_s), 0, 1e7},
    {"checkpoint_interval_s", T_DOUBLE, OFF(checkpoint_interval_s), 1, 1e6},
    {"max_upload_bytes", T_SIZE, OFF(max_upload_bytes), 1024, 68719476736.0},
    {"min_free_bytes", T_SIZE, OFF(min_free_bytes), 0, 1e18},
    {"umask", T_UMASK, OFF(umask), 0, 0777},
    {"log_file", T_STR0, OFF(log_file), 0, sizeof(((creepd_config *)0)->log_file)},
    {"sweep_max_grain_steps", T_DOUBLE, OFF(sweep_max_grain_steps), 1, 1e18},
    {"sweep_max_grains", T_INT, OFF(sweep_max_grains), 10, 1000000000},
    {"sweep_max_angle_runs", T_INT, OFF(sweep_max_angle_runs), 1, 4096},
    {"sweep_max_threads_per_angle", T_INT, OFF(sweep_max_threads_per_angle), 1, 1024},
    {"sweep_max_mpi_ranks", T_INT, OFF(sweep_max_mpi_ranks), 1, 4096},
    {"lammps_command", T_STR, OFF(lammps_command), 0, sizeof(((creepd_config *)0)->lammps_command)},
    {"mpirun_command", T_STR, OFF(mpirun_command), 0, sizeof(((creepd_config *)0)->mpirun_command)},
    {"mpirun_hostfile", T_STR0, OFF(mpirun_hostfile), 0, sizeof(((creepd_config *)0)->mpirun_hostfile)},
    {"mpirun_extra_args", T_STR0, OFF(mpirun_extra_args), 0, sizeof(((creepd_config *)0)->mpirun_extra_args)},
    /* Limits of the HTTP layer. */
    {"headers_timeout_s", T_INT, OFF(headers_timeout_s), 1, 3600},
    {"body_timeout_s", T_INT, OFF(body_timeout_s), 1, 86400},
    {"max_header_bytes", T_SIZE, OFF(max_header_bytes), 1024, 1048576},
    {"max_concurrent_uploads", T_INT, OFF(max_concurrent_uploads), 1, 1024},
    {"packing_read_max_bytes", T_SIZE, OFF(packing_read_max_bytes), 67108864.0, 1099511627776.0},
    {"packing_read_timeout_s", T_DOUBLE, OFF(packing_read_timeout_s), 0.1, 3600},
    {"allowed_origins", T_STR0, OFF(allowed_origins), 0, sizeof(((creepd_config *)0)->allowed_origins)},
    {"landscape_max_cell_steps", T_DOUBLE, OFF(landscape_max_cell_steps), 1, 1e18},
    {"landscape_max_result_json_bytes", T_DOUBLE, OFF(landscape_max_result_json_bytes), 1024, 1e12},
    {"landscape_max_result_h5_bytes", T_DOUBLE, OFF(landscape_max_result_h5_bytes), 1024, 1e13},
};

int config_set(creepd_config *c, const char *key, const char *value, char *err,
               size_t errlen) {
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    const key_def *k = &keys[i];
    if (strcmp(k->name, key) != 0) continue;
    char *field = (char *)c + k->offset;
    long l;
    double d;
    int lvl;
    switch (k->type) {
    case T_INT:
      if (parse_long(value, (long)k->lo, (long)k->hi, &l) < 0) break;
      *(int *)field = (int)l;
      return 0;
    case T_SIZE:
      if (parse_double(value, k->lo, k->hi, &d) < 0 || d != (double)(size_t)d) break;
      *(size_t *)field = (size_t)d;
      return 0;
    case T_DOUBLE:
      if (parse_double(value, k->lo, k->hi, &d) < 0) break;
      *(double *)field = d;
      return 0;
    case T_STR:
    case T_STR0:
      if ((k->type == T_STR && !value[0]) || strlen(value) >= (size_t)k->hi) break;
      snprintf(field, (size_t)k->hi, "%s", value);
      return 0;
    case T_LEVEL:
      if ((lvl = log_parse_level(value)) < 0) {
        snprintf(err, errlen, "%s: must be debug, info, warn or error, got \"%s\"", key, value);
        return -1;
      }
      *(int *)field = lvl;
      return 0;
    case T_UMASK:
      if (parse_umask(value, &lvl) < 0) {
        snprintf(err, errlen, "%s: must be an octal mask from 027 to 0777 that masks at least "
                 "027 (no group write, nothing for others: files 0640 or stricter), got \"%s\"",
                 key, value);
        return -1;
      }
      *(int *)field = lvl;
      return 0;
    case T_SYNC:
      if (strcmp(value, "normal") == 0) *(int *)field = 0;
      else if (strcmp(value, "full") == 0) *(int *)field = 1;
      else {
        snprintf(err, errlen, "%s: must be normal or full, got \"%s\"", key, value);
        return -1;
      }
      return 0;
    }
    if (k->type == T_STR)
      snprintf(err, errlen, "%s: must be a non-empty string shorter than %d bytes", key, (int)k->hi);
    else if (k->type == T_STR0)
      snprintf(err, errlen, "%s: must be shorter than %d bytes", key, (int)k->hi);
    else
      snprintf(err, errlen, "%s: must be a number in [%g, %g], got \"%s\"", key, k->lo, k->hi, value);
    return -1;
  }
  snprintf(err, errlen, "unknown setting \"%s\"", key);
  return -1;
}

/* One key's value as JSON, by its type. */
static json_t *key_json(const creepd_config *c, const key_def *k) {
  const char *field = (const char *)c + k->offset;
  switch (k->type) {
  case T_INT:
  case T_LEVEL:
  case T_UMASK:
  case T_SYNC: return json_integer(*(const int *)field);
  case T_SIZE: return json_integer((json_int_t) * (const size_t *)field);
  case T_DOUBLE: return json_real(*(const double *)field);
  case T_STR:
  case T_STR0: return json_string(field);
  }
  return NULL;
}

json_t *config_settings_json(const creepd_config *c) {
  json_t *o = json_object();
  for (size_t i = 0; o && i < sizeof keys / sizeof keys[0]; i++)
    if (json_object_set_new(o, keys[i].name, key_json(c, &keys[i])) < 0) {
      json_decref(o);
      o = NULL;
    }
  return o;
}

static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

int config_load_file(creepd_config *c, const char *path, char *err,
                     size_t errlen) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return -1;
  }
  char line[2048];
  int lineno = 0, rc = 0;
  while (rc == 0 && fgets(line, sizeof line, f)) {
    lineno++;
    char *s = trim(line);
    if (!*s || *s == '#') continue;
    char *eq = strchr(s, '=');
    char msg[512];
    if (!eq) {
      snprintf(err, errlen, "%s:%d: expected \"key = value\"", path, lineno);
      rc = -1;
      break;
    }
    *eq = '\0';
    char *key = trim(s), *value = trim(eq + 1);
    if (config_set(c, key, value, msg, sizeof msg) < 0) {
      snprintf(err, errlen, "%s:%d: %s", path, lineno, msg);
      rc = -1;
    }
  }
  fclose(f);
  return rc;
}

void config_usage(void) {
  fprintf(stderr,
          "usage: creepd serve [--config FILE] [--listen ADDR] [--port N]\n"
          "                    [--data-dir DIR] [--workers N] [--log-level L]\n"
          "                    [--max-upload-bytes N] [--checkpoint-interval-s S]\n"
          "                    [--lammps CMD] [--mpirun CMD] [--hostfile FILE]\n"
          "                    [--max-mpi-ranks N] [--socket PATH]\n"
          "                    [--tls-cert PEM --tls-key PEM] [--insecure-http]\n"
          "                    [--log-file FILE] [--min-free-bytes N]\n"
          "       creepd run SPEC.json --out DIR [--threads N]\n"
          "       creepd user [--data-dir DIR] add NAME [--admin] | list | revoke NAME | token NAME\n"
          "                                    | set NAME KEY=VALUE...\n"
          "       creepd gc [--data-dir DIR] [--dry-run]\n"
          "       creepd --version\n"
          "Flags override the config file; see deploy/creepd.conf.example.\n");
}

/* The flags of `creepd serve` (without "--") and the settings they set. */
static const char *const flag_map[][2] = {{"listen", "listen"},
                                       {"port", "port"},
                                       {"data-dir", "data_dir"},
                                       {"workers", "workers"},
                                       {"log-level", "log_level"},
                                       {"max-upload-bytes", "max_upload_bytes"},
                                       {"checkpoint-interval-s", "checkpoint_interval_s"},
                                       {"lammps", "lammps_command"},
                                       {"mpirun", "mpirun_command"},
                                       {"hostfile", "mpirun_hostfile"},
                                       {"max-mpi-ranks", "sweep_max_mpi_ranks"},
                                       {"socket", "socket_path"},
                                       {"tls-cert", "tls_cert"},
                                       {"tls-key", "tls_key"},
                                       {"insecure-http", "insecure_http"},
                                       {"log-file", "log_file"},
                                       {"min-free-bytes", "min_free_bytes"}};
#define N_FLAGS (sizeof flag_map / sizeof flag_map[0])

static const char *flag_key(const char *flag) {
  for (size_t i = 0; i < N_FLAGS; i++)
    if (strcmp(flag_map[i][0], flag) == 0) return flag_map[i][1];
  return NULL;
}

/* "unknown flag --NAME", with the nearest known flag when one is near. */
static void unknown_flag(const char *name, char *err, size_t errlen) {
  const char *names[N_FLAGS + 3] = {"config", "help"};
  for (size_t i = 0; i < N_FLAGS; i++) names[2 + i] = flag_map[i][0];
  const char *near = cr_suggest(name, names);
  snprintf(err, errlen, "unknown flag --%s%s%s%s", name, near ? " (did you mean --" : "",
           near ? near : "", near ? "?)" : "");
}

/* Splits "--name=value" or "--name value"; advances *i past what it used. */
static int flag_at(int argc, char **argv, int *i, char name[64],
                   const char **value, char *err, size_t errlen) {
  const char *a = argv[*i];
  if (strncmp(a, "--", 2) != 0) {
    snprintf(err, errlen, "unexpected argument \"%s\"", a);
    return -1;
  }
  const char *eq = strchr(a, '=');
  size_t n = eq ? (size_t)(eq - a - 2) : strlen(a + 2);
  if (n >= 64) n = 63;
  memcpy(name, a + 2, n);
  name[n] = '\0';
  if (strcmp(name, "help") == 0) { *value = NULL; return 0; }
  /* The one flag without a value: --insecure-http means insecure_http = 1. */
  if (!eq && strcmp(name, "insecure-http") == 0) { *value = "1"; return 0; }
  if (eq) *value = eq + 1;
  else if (*i + 1 < argc) *value = argv[++*i];
  else {
    snprintf(err, errlen, "--%s needs a value", name);
    return -1;
  }
  return 0;
}

int config_from_args(creepd_config *c, int argc, char **argv, char *err,
                     size_t errlen) {
  /* Pass 1: the config file, so that flags can override what it sets. */
  for (int i = 1; i < argc; i++) {
    char name[64];
    const char *value;
    if (flag_at(argc, argv, &i, name, &value, err, errlen) < 0) return -1;
    if (!value) { config_usage(); return 1; }
    if (strcmp(name, "config") == 0 &&
        config_load_file(c, value, err, errlen) < 0)
      return -1;
  }
  for (int i = 1; i < argc; i++) {
    char name[64];
    const char *value;
    if (flag_at(argc, argv, &i, name, &value, err, errlen) < 0) return -1;
    if (strcmp(name, "config") == 0) continue;
    const char *key = flag_key(name);
    if (!key) {
      unknown_flag(name, err, errlen);
      return -1;
    }
    char msg[512];
    if (config_set(c, key, value, msg, sizeof msg) < 0) {
      snprintf(err, errlen, "--%s: %s", name, msg);
      return -1;
    }
  }
  return 0;
}
