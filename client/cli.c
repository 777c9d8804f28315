/*
** cli: creepctl's command line (see cli.h).
*/
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exit_codes.h"
#include "suggest.h"

/* Options seen, as bits, checked against the command once it is known
** (options may come before the command name). */
enum {
  OPT_WAIT = 1 << 0,
  OPT_QUIET = 1 << 1,
  OPT_STATE = 1 << 2,
  OPT_KIND = 1 << 3,
  OPT_LIMIT = 1 << 4,
  OPT_CURSOR = 1 << 5,
  OPT_OUTPUT = 1 << 6,
  OPT_ADMIN = 1 << 7,
  OPT_FORMAT = 1 << 8,
  OPT_TABLE = 1 << 9,
  OPT_ANGLE = 1 << 10,
  OPT_NAME = 1 << 11,
  OPT_PRIORITY = 1 << 12,
  OPT_CREATED_AFTER = 1 << 13,
  OPT_CREATED_BEFORE = 1 << 14
};

typedef struct {
  const char *name;
  ctl_command command;
  int positionals; /* 0: none; 1: FILE or ID */
  int id_arg;      /* the positional is a job id */
  unsigned options;
} command_def;

static const command_def COMMANDS[] = {
  {"submit", CTL_CMD_SUBMIT, 1, 0, OPT_WAIT | OPT_QUIET | OPT_NAME | OPT_PRIORITY},
  {"list", CTL_CMD_LIST, 0, 0,
   OPT_STATE | OPT_KIND | OPT_LIMIT | OPT_CURSOR | OPT_NAME | OPT_CREATED_AFTER |
       OPT_CREATED_BEFORE},
  {"status", CTL_CMD_STATUS, 1, 1, 0},
  {"wait", CTL_CMD_WAIT, 1, 1, 0},
  {"cancel", CTL_CMD_CANCEL, 1, 1, 0},
  {"purge", CTL_CMD_PURGE, 1, 1, 0},
  {"result", CTL_CMD_RESULT, 1, 1, 0},
  {"fetch", CTL_CMD_FETCH, 1, 1, OPT_OUTPUT | OPT_FORMAT | OPT_TABLE | OPT_ANGLE},
  {"health", CTL_CMD_HEALTH, 0, 0, 0},
  {"user", CTL_CMD_USER, 2, 0, OPT_ADMIN}, /* user SUB [NAME]: check_user */
};
#define N_COMMANDS (sizeof COMMANDS / sizeof COMMANDS[0])

static const char *const STATES[] = {"queued", "running", "succeeded",
                                     "failed", "cancelled", NULL};

/* In the order of the OPT_ bits. */
static const char *const OPTION_NAMES[] = {"--wait", "--quiet", "--state",
                                           "--kind", "--limit", "--cursor",
                                           "--output", "--admin", "--format",
                                           "--table", "--theta", "--name",
                                           "--priority", "--created-after",
                                           "--created-before"};

/* Every long option, for the "did you mean" of an unknown one. */
static const char *const LONG_OPTIONS[] = {
    "--wait", "--quiet", "--state", "--kind", "--limit", "--cursor", "--output",
    "--admin", "--format", "--table", "--theta", "--perturbation", "--name", "--priority",
    "--created-after", "--created-before", "--server", "--token", "--socket", "--json",
    "--help", "--version", NULL};

static const char *const COMMAND_NAMES[] = {"submit", "list", "status", "wait", "cancel",
                                            "purge", "result", "fetch", "health", "user",
                                            "help", NULL};

static const command_def *find_command(const char *name) {
  for (size_t i = 0; i < N_COMMANDS; i++)
    if (strcmp(COMMANDS[i].name, name) == 0) return &COMMANDS[i];
  return NULL;
}

const char *ctl_command_name(ctl_command c) {
  for (size_t i = 0; i < N_COMMANDS; i++)
    if (COMMANDS[i].command == c) return COMMANDS[i].name;
  return "";
}

int ctl_parse_job_id(const char *s, long long *id) {
  if (!s || !*s || strlen(s) > 16) return -1;
  long long v = 0;
  for (const char *p = s; *p; p++) {
    if (*p < '0' || *p > '9') return -1;
    v = v * 10 + (*p - '0');
  }
  if (v < 1 || v > (1LL << 53)) return -1;
  *id = v;
  return 0;
}

static int parse_limit(const char *s, long long *out) {
  if (ctl_parse_job_id(s, out) != 0 || *out > 1000000) return -1;
  return 0;
}

/* -100 .. 100, the server's range for a job's priority. */
static int parse_priority(const char *s, int *out) {
  long long v;
  int neg = s[0] == '-';
  if (ctl_parse_job_id(s + neg, &v) != 0) {
    if (strcmp(s + neg, "0") != 0) return -1;
    v = 0;
  }
  if (v > 100) return -1;
  *out = (int)(neg ? -v : v);
  return 0;
}

/* "YYYY-MM-DDTHH:MM:SS[.fff]Z": the form the server prints created_at in
** and accepts in ?created_after= (docs/daemon.md); checked here so that a
** typo names the flag. */
int ctl_valid_timestamp(const char *s) {
  static const char shape[] = "dddd-dd-ddTdd:dd:dd";
  size_t i = 0;
  for (; shape[i]; i++) {
    char c = s[i];
    if (shape[i] == 'd' ? (c < '0' || c > '9') : c != shape[i]) return 0;
  }
  if (s[i] == '.') {
    size_t digits = 0;
    for (i++; s[i] >= '0' && s[i] <= '9'; i++) digits++;
    if (digits < 1 || digits > 3) return 0;
  }
  return s[i] == 'Z' && s[i + 1] == '\0';
}

static int valid_server(const char *url) {
  const char *rest = NULL;
  if (strncmp(url, "http://", 7) == 0) rest = url + 7;
  else if (strncmp(url, "https://", 8) == 0) rest = url + 8;
  return rest && *rest && *rest != '/';
}

static int fail(char *err, size_t errn, const char *fmt, const char *arg) {
  snprintf(err, errn, fmt, arg ? arg : "");
  return CTL_EXIT_USAGE;
}

/* "WHAT 'word'", and the nearest known name when there is one; a value
** given with '=' is left out of the comparison. */
static int unknown(char *err, size_t errn, const char *what, const char *word,
                   const char *const *known) {
  char name[80], hint[120];
  snprintf(name, sizeof name, "%.*s", (int)strcspn(word, "="), word);
  snprintf(err, errn, "%s '%s'%s", what, word, cr_suggest_text(hint, sizeof hint, name, known));
  return CTL_EXIT_USAGE;
}

/* Long options take "--opt VALUE" or "--opt=VALUE".  Returns the value (and
** advances *i past a separate value), or NULL if this is not that option. */
static const char *opt_value(const char *name, int argc, char *const argv[],
                             int *i, int *missing) {
  const char *a = argv[*i];
  size_t n = strlen(name);
  if (strncmp(a, name, n) != 0) return NULL;
  if (a[n] == '=') return a + n + 1;
  if (a[n] != '\0') return NULL;
  if (*i + 1 >= argc) { *missing = 1; return NULL; }
  return argv[++*i];
}

typedef struct {
  unsigned seen;
  const char *positional[3];
  int n_positional;
  const char *limit_text;
  const char *priority_text;
} parse_state;

/* One option token; returns 0, or CTL_EXIT_USAGE. */
static int parse_option(int argc, char *const argv[], int *i, ctl_args *a,
                        parse_state *ps, char *err, size_t errn) {
  const char *arg = argv[*i];
  const char *v;
  int missing = 0;
  if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) { a->help = 1; return 0; }
  if (!strcmp(arg, "--version")) { a->version = 1; return 0; }
  if (!strcmp(arg, "--json")) { a->json = 1; return 0; }
  if (!strcmp(arg, "--admin")) { ps->seen |= OPT_ADMIN; a->admin = 1; return 0; }
  if (!strcmp(arg, "--wait") || !strcmp(arg, "-w")) { ps->seen |= OPT_WAIT; a->wait = 1; return 0; }
  if (!strcmp(arg, "--quiet") || !strcmp(arg, "-q")) { ps->seen |= OPT_QUIET; a->quiet = 1; return 0; }
  if (!strcmp(arg, "-o")) {
    if (*i + 1 >= argc) return fail(err, errn, "option -o needs a file name", NULL);
    ps->seen |= OPT_OUTPUT;
    a->output = argv[++*i];
    return 0;
  }
  if ((v = opt_value("--server", argc, argv, i, &missing))) { a->server = v; return 0; }
  if ((v = opt_value("--token", argc, argv, i, &missing))) { a->token = v; return 0; }
  if ((v = opt_value("--socket", argc, argv, i, &missing))) { a->socket = v; return 0; }
  if ((v = opt_value("--output", argc, argv, i, &missing))) { ps->seen |= OPT_OUTPUT; a->output = v; return 0; }
  if ((v = opt_value("--state", argc, argv, i, &missing))) { ps->seen |= OPT_STATE; a->state = v; return 0; }
  if ((v = opt_value("--kind", argc, argv, i, &missing))) { ps->seen |= OPT_KIND; a->kind = v; return 0; }
  if ((v = opt_value("--cursor", argc, argv, i, &missing))) { ps->seen |= OPT_CURSOR; a->cursor = v; return 0; }
  if ((v = opt_value("--format", argc, argv, i, &missing))) { ps->seen |= OPT_FORMAT; a->format = v; return 0; }
  if ((v = opt_value("--table", argc, argv, i, &missing))) { ps->seen |= OPT_TABLE; a->table = v; return 0; }
  if ((v = opt_value("--theta", argc, argv, i, &missing))) { ps->seen |= OPT_ANGLE; a->theta = v; return 0; }
  if ((v = opt_value("--perturbation", argc, argv, i, &missing))) { ps->seen |= OPT_ANGLE; a->perturbation = v; return 0; }
  if ((v = opt_value("--limit", argc, argv, i, &missing))) { ps->seen |= OPT_LIMIT; ps->limit_text = v; return 0; }
  if ((v = opt_value("--name", argc, argv, i, &missing))) { ps->seen |= OPT_NAME; a->name = v; return 0; }
  if ((v = opt_value("--priority", argc, argv, i, &missing))) { ps->seen |= OPT_PRIORITY; ps->priority_text = v; return 0; }
  if ((v = opt_value("--created-after", argc, argv, i, &missing))) { ps->seen |= OPT_CREATED_AFTER; a->created_after = v; return 0; }
  if ((v = opt_value("--created-before", argc, argv, i, &missing))) { ps->seen |= OPT_CREATED_BEFORE; a->created_before = v; return 0; }
  if (missing) return fail(err, errn, "option %s needs a value", arg);
  return unknown(err, errn, "unknown option", arg, LONG_OPTIONS);
}

static int check_fetch(const ctl_args *a, char *err, size_t errn);
static int check_limits(ctl_args *a, const parse_state *ps, char *err, size_t errn,
                        long long *limit);

static int check_values(ctl_args *a, const parse_state *ps, char *err,
                        size_t errn, long long *limit) {
  if (!valid_server(a->server))
    return fail(err, errn, "server URL must start with http:// or https:// and name a host, got '%s'", a->server);
  if (a->socket && !*a->socket) return fail(err, errn, "--socket needs a socket path", NULL);
  if (a->state) {
    int ok = 0;
    for (const char *const *s = STATES; *s; s++) ok |= !strcmp(*s, a->state);
    if (!ok) return fail(err, errn, "--state must be one of queued, running, succeeded, failed, cancelled; got '%s'", a->state);
  }
  if (a->kind && !*a->kind) return fail(err, errn, "--kind needs a kind name", NULL);
  if (a->output && !*a->output) return fail(err, errn, "-o needs a file name", NULL);
  return check_fetch(a, err, errn) ? CTL_EXIT_USAGE : check_limits(a, ps, err, errn, limit);
}

/* A finite decimal number (it goes into the query string as it is). */
static int number_text(const char *s) {
  if (!s || !*s || strlen(s) > 32 || strspn(s, "0123456789.eE-") != strlen(s)) return 0;
  char *end;
  double v = strtod(s, &end);
  return *end == '\0' && isfinite(v);
}

/* fetch --format lammps-data|dump: --theta T [--perturbation A] pick the angle. */
static int check_angle(const ctl_args *a, char *err, size_t errn) {
  int lammps = a->format && (!strcmp(a->format, "lammps-data") || !strcmp(a->format, "dump"));
  if (!lammps && (a->theta || a->perturbation))
    return fail(err, errn, "--theta and --perturbation go only with --format lammps-data or dump", NULL);
  if (lammps && !a->theta)
    return fail(err, errn, "--format %s needs --theta DEG (and --perturbation M unless 0)", a->format);
  if (a->theta && !number_text(a->theta))
    return fail(err, errn, "--theta must be a number, got '%s'", a->theta);
  if (a->perturbation && !number_text(a->perturbation))
    return fail(err, errn, "--perturbation must be a number, got '%s'", a->perturbation);
  return 0;
}

/* fetch --format h5 (the default), csv with --table (the export names of
** server/api_export.c; the server answers 404 for any other), lammps-data
** or dump with --theta (server/api_final_state.c). */
static int check_fetch(const ctl_args *a, char *err, size_t errn) {
  static const char *const formats[] = {"h5", "csv", "lammps-data", "dump", NULL};
  int known = !a->format;
  for (const char *const *f = formats; a->format && *f; f++) known |= !strcmp(*f, a->format);
  if (!known)
    return fail(err, errn, "--format must be h5, csv, lammps-data or dump, got '%s'", a->format);
  if (check_angle(a, err, errn)) return CTL_EXIT_USAGE;
  int csv = a->format && !strcmp(a->format, "csv");
  if (csv && !a->table)
    return fail(err, errn, "--format csv needs --table summaries, angles or profiles", NULL);
  if (!csv && a->table) return fail(err, errn, "--table goes only with --format csv", NULL);
  for (const char *t = a->table; t && *t; t++)
    if (!((*t >= 'a' && *t <= 'z') || *t == '_'))
      return fail(err, errn, "--table must be a table name (summaries, angles, profiles), got '%s'",
                  a->table);
  if (a->table && !*a->table) return fail(err, errn, "--table needs a table name", NULL);
  return 0;
}

/* --limit, --priority and the --created-* times. */
static int check_limits(ctl_args *a, const parse_state *ps, char *err, size_t errn,
                        long long *limit) {
  if (ps->limit_text && parse_limit(ps->limit_text, limit) != 0)
    return fail(err, errn, "--limit must be an integer from 1 to 1000000, got '%s'", ps->limit_text);
  if (ps->priority_text && parse_priority(ps->priority_text, &a->priority) != 0)
    return fail(err, errn, "--priority must be an integer from -100 to 100, got '%s'", ps->priority_text);
  a->has_priority = ps->priority_text != NULL;
  if (a->created_after && !ctl_valid_timestamp(a->created_after))
    return fail(err, errn, "--created-after must be a UTC time YYYY-MM-DDTHH:MM:SSZ, got '%s'", a->created_after);
  if (a->created_before && !ctl_valid_timestamp(a->created_before))
    return fail(err, errn, "--created-before must be a UTC time YYYY-MM-DDTHH:MM:SSZ, got '%s'", a->created_before);
  return 0;
}

/* user add|revoke|token NAME, user list. */
static int check_user(ctl_args *a, const parse_state *ps, char *err, size_t errn) {
  static const char *const subs[] = {"add", "list", "revoke", "token", NULL};
  const char *sub = ps->n_positional > 1 ? ps->positional[1] : NULL;
  int known = 0;
  for (const char *const *s = subs; sub && *s; s++) known |= !strcmp(*s, sub);
  if (!known)
    return fail(err, errn, "user: expected add, list, revoke or token, got '%s'", sub ? sub : "");
  int wants_name = strcmp(sub, "list") != 0;
  if (ps->n_positional != 2 + wants_name)
    return fail(err, errn, wants_name ? "user %s: expected one user NAME" : "user %s: takes no NAME", sub);
  if (a->admin && strcmp(sub, "add") != 0)
    return fail(err, errn, "user %s: --admin goes only with user add", sub);
  a->user_sub = sub;
  a->user_name = wants_name ? ps->positional[2] : NULL;
  return 0;
}

static int check_command(const command_def *cmd, ctl_args *a, const parse_state *ps,
                         char *err, size_t errn) {
  unsigned extra = ps->seen & ~cmd->options;
  for (size_t b = 0; b < sizeof OPTION_NAMES / sizeof OPTION_NAMES[0]; b++)
    if (extra & (1u << b)) {
      snprintf(err, errn, "%s: option %s does not apply to this command", cmd->name, OPTION_NAMES[b]);
      return CTL_EXIT_USAGE;
    }
  if (cmd->command == CTL_CMD_USER) return check_user(a, ps, err, errn);
  int given = ps->n_positional - 1;
  if (given < cmd->positionals) {
    snprintf(err, errn, "%s: missing %s", cmd->name, cmd->id_arg ? "job ID" : "spec FILE");
    return CTL_EXIT_USAGE;
  }
  if (given > cmd->positionals) {
    snprintf(err, errn, "%s: unexpected argument '%s'", cmd->name, ps->positional[1 + cmd->positionals]);
    return CTL_EXIT_USAGE;
  }
  if (cmd->positionals && cmd->id_arg && ctl_parse_job_id(ps->positional[1], &a->id) != 0) {
    snprintf(err, errn, "%s: job ID must be a positive integer, got '%s'", cmd->name, ps->positional[1]);
    return CTL_EXIT_USAGE;
  }
  if (cmd->positionals && !cmd->id_arg) a->file = ps->positional[1];
  return 0;
}

int ctl_args_parse(int argc, char *const argv[], const char *env_url,
                   ctl_args *a, char *err, size_t errn) {
  memset(a, 0, sizeof *a);
  err[0] = '\0';
  a->server = (env_url && *env_url) ? env_url : CTL_DEFAULT_SERVER;
  parse_state ps = {0};
  int options_done = 0;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (!options_done && !strcmp(arg, "--")) { options_done = 1; continue; }
    if (!options_done && arg[0] == '-' && arg[1] != '\0') {
      int rc = parse_option(argc, argv, &i, a, &ps, err, errn);
      if (rc) return rc;
      continue;
    }
    /* command, its argument, and the first surplus one (for the message) */
    if (ps.n_positional < 3) ps.positional[ps.n_positional] = arg;
    ps.n_positional++;
  }
  if (a->help || a->version) return 0;
  if (ps.n_positional == 0) return fail(err, errn, "no command given", NULL);
  if (!strcmp(ps.positional[0], "help")) { a->help = 1; return 0; }
  const command_def *cmd = find_command(ps.positional[0]);
  if (!cmd) return unknown(err, errn, "unknown command", ps.positional[0], COMMAND_NAMES);
  a->command = cmd->command;
  int rc = check_values(a, &ps, err, errn, &a->limit);
  if (rc) return rc;
  return check_command(cmd, a, &ps, err, errn);
}

const char *ctl_usage_text(void) {
  return
"usage: creepctl [--server URL | --socket PATH] [--token TOKEN] [--json] COMMAND [ARGS]\n"
"\n"
"Talks to a creepd daemon over its HTTP API (/v1).\n"
"\n"
"Commands:\n"
"  submit FILE.json [--wait] [-q] [--name NAME] [--priority P]\n"
"                                  submit a job spec (FILE '-' reads stdin), or\n"
"                                  a JSON array of specs (all or none stored);\n"
"                                  --wait follows it to the end, -q prints\n"
"                                  only the new job's id; --name and\n"
"                                  --priority (-100..100) replace the spec's\n"
"  list [--state S] [--kind K] [--name PREFIX] [--created-after T]\n"
"       [--created-before T] [--limit N] [--cursor C]\n"
"                                  list jobs, newest first (S: queued, running,\n"
"                                  succeeded, failed, cancelled; T: UTC as\n"
"                                  2026-12-22T04:00:00Z, after inclusive,\n"
"                                  before exclusive)\n"
"  status ID                       show one job\n"
"  wait ID                         follow a job to the end: a live progress bar\n"
"                                  with ETA on a terminal, plain lines otherwise\n"
"  cancel ID                       cancel a queued or running job\n"
"  purge ID                        remove a finished job, its result and rows\n"
"  result ID                       a readable summary of a job's result\n"
"  fetch ID [-o FILE.h5]           download the HDF5 result (default job-ID.h5),\n"
"                                  checked against the server's SHA-256; an\n"
"                                  interrupted download resumes when run again\n"
"  fetch ID --format csv --table T [-o FILE.csv]\n"
"                                  a job's rows as CSV (T: summaries, angles,\n"
"                                  profiles; default job-ID-T.csv)\n"
"  fetch ID --format lammps-data|dump --theta DEG [--perturbation M] [-o FILE]\n"
"                                  a sweep angle's final grains for LAMMPS or\n"
"                                  OVITO (default job-ID-thetaDEG-AM.data|.dump)\n"
"  health                          check that the daemon answers\n"
"  user add NAME [--admin]         (admins) a new user; prints its token once\n"
"  user list                       (admins) every user: admin, active, created\n"
"  user revoke NAME                (admins) the user's token stops working\n"
"  user token NAME                 (admins) a new token (the old one stops working)\n"
"\n"
"Options:\n"
"  --server URL   the daemon (default: $CREEPD_URL, else " CTL_DEFAULT_SERVER ")\n"
"  --token TOKEN  the bearer token (default: $CREEPD_TOKEN, else the file\n"
"                 ~/.config/creepd/token, refused if group or others may\n"
"                 read it); a token on the command line shows in ps\n"
"  --socket PATH  talk to the daemon over its Unix socket (creepd --socket;\n"
"                 default: $CREEPD_SOCKET): the caller is your Unix user, as\n"
"                 the kernel says, and no token is sent\n"
"  --json         print the server's JSON instead of a summary\n"
"  --help, --version\n"
"\n"
"Exit status (scripts may rely on these):\n"
"  0  success; for wait and submit --wait: the job succeeded\n"
"  1  the job failed\n"
"  2  local error: a file could not be read or written, or the server's\n"
"     answer was not understood\n"
"  3  the job was cancelled\n"
"  4  usage error (bad command line)\n"
"  5  connection error: the daemon could not be reached\n"
"  6  HTTP error: the server refused the request (4xx/5xx); its message and\n"
"     the offending field are printed\n"
"  130  interrupted while waiting (the job goes on running on the server)\n";
}
