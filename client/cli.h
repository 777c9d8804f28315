/*
** cli: creepctl's command line, parsed into one plain record.
**
** Parsing is pure (no I/O, no environment reads: the caller passes
** $CREEPD_URL in) so that every accepted and refused command line is unit
** tested.  Global options (--server, --json) may stand before or after the
** command name.
*/
#ifndef CTL_CLI_H
#define CTL_CLI_H

#include <stddef.h>

#define CTL_DEFAULT_SERVER "http://127.0.0.1:8080"

typedef enum {
  CTL_CMD_NONE = 0,
  CTL_CMD_SUBMIT,
  CTL_CMD_LIST,
  CTL_CMD_STATUS,
  CTL_CMD_WAIT,
  CTL_CMD_CANCEL,
  CTL_CMD_PURGE,
  CTL_CMD_RESULT,
  CTL_CMD_FETCH,
  CTL_CMD_HEALTH,
  CTL_CMD_USER
} ctl_command;

typedef struct ctl_args {
  ctl_command command;
  const char *server;  /* --server, else $CREEPD_URL, else the default */
  const char *token;   /* --token; NULL: $CREEPD_TOKEN or the token file */
  const char *socket;  /* --socket; NULL: $CREEPD_SOCKET (read by main) */
  int json;            /* --json: print the server's JSON, not a summary */
  int help;            /* --help / help: print usage, exit 0 */
  int version;         /* --version */
  const char *file;    /* submit: spec file, "-" for stdin */
  int wait;            /* submit --wait */
  int quiet;           /* submit -q: print only the job id */
  long long id;        /* status, wait, cancel, result, fetch */
  const char *state;   /* list --state */
  const char *kind;    /* list --kind */
  const char *cursor;  /* list --cursor */
  long long limit;     /* list --limit; 0: the server's default */
  const char *output;  /* fetch -o; NULL: job-ID.h5 */
  const char *format;  /* fetch --format h5 (NULL too) or csv */
  const char *table;   /* fetch --table, with --format csv */
  const char *theta;   /* fetch --theta, with --format lammps-data or dump */
  const char *perturbation; /* fetch --perturbation; NULL: 0 */
  const char *user_sub;  /* user: add, list, revoke or token */
  const char *user_name; /* user add|revoke|token NAME */
  int admin;             /* user add --admin */
  const char *name;      /* submit --name: the job's name; list --name: a prefix */
  int priority;          /* submit --priority, when has_priority */
  int has_priority;
  const char *created_after;  /* list --created-after (RFC 3339 UTC) */
  const char *created_before; /* list --created-before */
} ctl_args;

/* Returns 0, or CTL_EXIT_USAGE with a one-line reason in err. */
int ctl_args_parse(int argc, char *const argv[], const char *env_url,
                   ctl_args *args, char *err, size_t errn);

/* A job id: decimal digits only, 1 .. 2^53 (ids travel as JSON numbers). */
int ctl_parse_job_id(const char *s, long long *id);

const char *ctl_command_name(ctl_command c);

/* "YYYY-MM-DDTHH:MM:SS[.f{1,3}]Z", the API's timestamps. */
int ctl_valid_timestamp(const char *s);

/* The full --help text. */
const char *ctl_usage_text(void);

#endif
