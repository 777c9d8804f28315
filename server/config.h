/*
** config: creepd's settings, from defaults, then a config file of
** "key = value" lines, then command-line flags (flags win).  Every key is
** documented in deploy/creepd.conf.example.
*/
#ifndef CREEPD_CONFIG_H
#define CREEPD_CONFIG_H

#include <jansson.h>
#include <stddef.h>

typedef struct creepd_config {
  char listen[64];               /* IPv4 or IPv6 literal; never "all" unless asked */
  int port;                      /* 0: any free port (written to creepd.lock) */
  char data_dir[1024];
  int workers;                   /* computing threads */
  int log_level;                 /* log_level */
  int http_threads;              /* libmicrohttpd thread pool */
  size_t max_body_bytes;         /* 413 beyond */
  int connection_timeout_s;      /* idle connections are closed after this */
  int connection_limit;
  int per_ip_connection_limit;
  size_t connection_memory_limit_bytes;
  int threads_per_job;           /* cr_run_ctx.threads */
  int worker_nice;               /* nice increment of worker threads */
  int db_sync_full;              /* 1: synchronous=FULL (power-loss safe) */
  double shutdown_grace_s;       /* wait this long for workers on SIGTERM */
  int max_attempts;              /* a job interrupted this often fails */
  int user_max_running_slots;    /* fair share: worker slots one user's jobs may hold; 0: all */
  /* Quotas (docs/daemon.md, "Quotas and back-pressure"); 0: no limit.
  ** `creepd user set` overrides the per-user ones for one user. */
  int user_max_queued_jobs;      /* 429 beyond */
  size_t user_max_stored_bytes;  /* 507 at or beyond */
  int user_max_submissions_per_minute; /* 429 beyond */
  int max_queued_jobs;           /* every user's queued jobs: 503 beyond */
  int retry_after_s;             /* Retry-After of a full queue */
  char tls_cert[1024];           /* --tls-cert: PEM certificate (chain); "": plain HTTP */
  char tls_key[1024];            /* --tls-key: its PEM private key */
  int insecure_http;             /* 1: plain HTTP on a non-loopback address (warned) */
  char socket_path[256];         /* --socket: also serve on this Unix socket; "": none */
  int socket_auto_users;         /* 1: a Unix user on the socket becomes a creepd user */
  double retain_days;            /* results older are purged (tombstones); 0: kept */
  double retain_check_interval_s; /* how often the retention pass runs */
  int progress_interval_ms;      /* progress writes to the store at most this often */
  double event_keepalive_s;      /* GET /v1/events: a comment after this long idle */
  int max_event_streams;         /* open event streams, all users: 429 beyond */
  int max_event_streams_per_user; /* open event streams of one user: 429 beyond */
  double event_stream_lifetime_s; /* an event stream ends after this long (0: never) */
  double checkpoint_interval_s;  /* handed to kinds that checkpoint */
  size_t max_upload_bytes;       /* POST /v1/packings bodies: 413 beyond */
  /* Faults (docs/daemon.md, "Faults: disk, signals, permissions"). */
  size_t min_free_bytes;         /* below it: health degraded, submissions 507 */
  int umask;                     /* the process's umask; masks at least 027 */
  char log_file[1024];           /* "": stderr; else appended to, reopened on SIGHUP */
  /* dem_sweep limits and the LAMMPS launch (handed to the kind with the
  ** other settings, config_settings_json); strings may be empty where
  ** noted. */
  double sweep_max_grain_steps;  /* estimated cost above this: 422 */
  int sweep_max_grains;
  int sweep_max_angle_runs;
  int sweep_max_threads_per_angle;
  int sweep_max_mpi_ranks;
  char lammps_command[1024];
  char mpirun_command[1024];
  char mpirun_hostfile[1024];    /* "" : none */
  char mpirun_extra_args[1024];  /* "" : none */
  /* Limits of the HTTP layer (http_gate.c, http.c; docs/daemon.md). */
  int headers_timeout_s;         /* a request head must be in within this: 408 */
  int body_timeout_s;            /* a request body within this of its head: 408 */
  size_t max_header_bytes;       /* a larger request head: 431 */
  int max_concurrent_uploads;    /* more packing uploads at once: 503 */
  /* An HDF5 upload is read by a child with this much memory and time
  ** (packing_sandbox.h): 422 beyond. */
  size_t packing_read_max_bytes;
  double packing_read_timeout_s;
  char allowed_origins[1024];    /* Origins allowed to change state, comma-separated */
  /* landscape limits (engine/landscape/landscape_limits.h): estimated
  ** cost and result sizes above these: 422 */
  double landscape_max_cell_steps;
  double landscape_max_result_json_bytes;
  double landscape_max_result_h5_bytes;
} creepd_config;

void config_defaults(creepd_config *c);
/* Sets one key from its text value; 0 or -1 with a message in err. */
int config_set(creepd_config *c, const char *key, const char *value,
               char *err, size_t errlen);
/* Reads a config file; errors name file and line. */
int config_load_file(creepd_config *c, const char *path, char *err,
                     size_t errlen);
/* Parses `creepd serve` arguments (argv[0] is "serve"): --config first, then
** the other flags on top.  Returns 0, 1 for --help (usage printed), -1 on
** error (message in err). */
int config_from_args(creepd_config *c, int argc, char **argv, char *err,
                     size_t errlen);
void config_usage(void);
/* Every key and its value (numbers, strings), the settings handed to the
** kinds (kinds_configure); NULL when out of memory. */
json_t *config_settings_json(const creepd_config *c);

#endif
