/*
** test_cli: creepctl's command-line parsing — every command's accepted form,
** the refused ones (each a usage error with a reason), --server/CREEPD_URL
** precedence and job-id rules.
*/
#include <stdarg.h>

#include "check.h"
#include "cli.h"
#include "exit_codes.h"

static int parse(const char *env, ctl_args *a, char *err, size_t n, ...) {
  char *argv[32];
  int argc = 0;
  va_list ap;
  argv[argc++] = "creepctl";
  va_start(ap, n);
  for (char *s; (s = va_arg(ap, char *)) != NULL && argc < 31;) argv[argc++] = s;
  va_end(ap);
  argv[argc] = NULL;
  return ctl_args_parse(argc, argv, env, a, err, n);
}

#define P(env, ...) parse(env, &a, err, sizeof err, __VA_ARGS__, (char *)NULL)

static void test_commands(void) {
  ctl_args a;
  char err[256];
  CHECK_INT(P(NULL, "submit", "spec.json"), 0);
  CHECK_INT(a.command, CTL_CMD_SUBMIT);
  CHECK_STR(a.file, "spec.json");
  CHECK_INT(a.wait, 0);
  CHECK_STR(a.server, CTL_DEFAULT_SERVER);

  CHECK_INT(P(NULL, "submit", "--wait", "-"), 0);
  CHECK_STR(a.file, "-");
  CHECK_INT(a.wait, 1);
  CHECK_INT(P(NULL, "submit", "-q", "-w", "x.json"), 0);
  CHECK_INT(a.quiet, 1);
  CHECK_INT(a.wait, 1);

  CHECK_INT(P(NULL, "list", "--state", "running", "--kind=landscape", "--limit", "20"), 0);
  CHECK_INT(a.command, CTL_CMD_LIST);
  CHECK_STR(a.state, "running");
  CHECK_STR(a.kind, "landscape");
  CHECK_INT(a.limit, 20);
  CHECK(a.cursor == NULL);
  CHECK_INT(P(NULL, "submit", "s.json", "--name", "run 3", "--priority", "-5"), 0);
  CHECK_STR(a.name, "run 3");
  CHECK_INT(a.has_priority, 1);
  CHECK_INT(a.priority, -5);
  CHECK_INT(P(NULL, "submit", "s.json", "--priority=0"), 0);
  CHECK_INT(a.has_priority, 1);
  CHECK_INT(a.priority, 0);
  CHECK_INT(P(NULL, "submit", "s.json"), 0);
  CHECK_INT(a.has_priority, 0);
  CHECK_INT(P(NULL, "list", "--name", "fig", "--created-after", "2026-12-22T04:00:00Z",
              "--created-before=2026-12-23T00:00:00.5Z"), 0);
  CHECK_STR(a.name, "fig");
  CHECK_STR(a.created_after, "2026-12-22T04:00:00Z");
  CHECK_STR(a.created_before, "2026-12-23T00:00:00.5Z");
  CHECK_INT(P(NULL, "list", "--cursor", "abc=="), 0);
  CHECK_STR(a.cursor, "abc==");
  CHECK_INT(a.limit, 0);

  static const struct { const char *name; ctl_command c; } id_cmds[] = {
    {"status", CTL_CMD_STATUS}, {"wait", CTL_CMD_WAIT}, {"cancel", CTL_CMD_CANCEL},
    {"result", CTL_CMD_RESULT}, {"fetch", CTL_CMD_FETCH}};
  for (size_t i = 0; i < sizeof id_cmds / sizeof id_cmds[0]; i++) {
    CHECK_INT(P(NULL, id_cmds[i].name, "42"), 0);
    CHECK_INT(a.command, id_cmds[i].c);
    CHECK_INT(a.id, 42);
  }
  CHECK_INT(P(NULL, "fetch", "7", "-o", "out.h5"), 0);
  CHECK_STR(a.output, "out.h5");
  CHECK_INT(P(NULL, "fetch", "--output=o2.h5", "7"), 0);
  CHECK_STR(a.output, "o2.h5");
  CHECK_INT(a.id, 7);
  CHECK_INT(P(NULL, "health"), 0);
  CHECK_INT(a.command, CTL_CMD_HEALTH);
}

static void test_global_options(void) {
  ctl_args a;
  char err[256];
  CHECK_INT(P("http://env:1", "status", "3"), 0);
  CHECK_STR(a.server, "http://env:1");
  CHECK_INT(P("http://env:1", "--server", "http://flag:2", "status", "3"), 0);
  CHECK_STR(a.server, "http://flag:2");
  CHECK_INT(P("", "status", "3", "--server=https://after:3/prefix"), 0);
  CHECK_STR(a.server, "https://after:3/prefix");
  CHECK_INT(P(NULL, "--json", "result", "9"), 0);
  CHECK_INT(a.json, 1);
  CHECK_INT(P(NULL, "--help"), 0);
  CHECK_INT(a.help, 1);
  CHECK_INT(P(NULL, "help"), 0);
  CHECK_INT(a.help, 1);
  CHECK_INT(P(NULL, "status", "--help"), 0);
  CHECK_INT(a.help, 1);
  CHECK_INT(P(NULL, "--version"), 0);
  CHECK_INT(a.version, 1);
  /* "--" ends options: a spec file may be named "-x.json" */
  CHECK_INT(P(NULL, "submit", "--", "-x.json"), 0);
  CHECK_STR(a.file, "-x.json");
  CHECK(a.socket == NULL);
  CHECK_INT(P(NULL, "--socket", "/run/creepd.sock", "list"), 0);
  CHECK_STR(a.socket, "/run/creepd.sock");
  CHECK_INT(P(NULL, "health", "--socket=/tmp/s"), 0);
  CHECK_STR(a.socket, "/tmp/s");
}

static void refused(const char *want_in_err, int rc, const char *err) {
  CHECK_INT(rc, CTL_EXIT_USAGE);
  CHECK_HAS(err, want_in_err);
}

static void test_refused(void) {
  ctl_args a;
  char err[256];
  refused("no command", P(NULL, "--json"), err);
  refused("unknown command 'frobnicate'", P(NULL, "frobnicate"), err);
  refused("status: missing job ID", P(NULL, "status"), err);
  refused("submit: missing spec FILE", P(NULL, "submit", "--wait"), err);
  refused("unexpected argument 'extra'", P(NULL, "status", "4", "extra"), err);
  refused("unexpected argument 'x'", P(NULL, "list", "x"), err);
  refused("job ID must be a positive integer, got '0'", P(NULL, "status", "0"), err);
  refused("got '-3'", P(NULL, "cancel", "--", "-3"), err);
  refused("got '12abc'", P(NULL, "wait", "12abc"), err);
  refused("got '../1'", P(NULL, "result", "../1"), err);
  refused("got '99999999999999999'", P(NULL, "result", "99999999999999999"), err);
  refused("--wait does not apply", P(NULL, "status", "--wait", "4"), err);
  refused("--output does not apply", P(NULL, "status", "4", "-o", "x"), err);
  refused("--state does not apply", P(NULL, "submit", "f", "--state", "queued"), err);
  refused("--state must be one of", P(NULL, "list", "--state", "done"), err);
  refused("--limit must be an integer", P(NULL, "list", "--limit", "0"), err);
  refused("--limit must be an integer", P(NULL, "list", "--limit", "ten"), err);
  refused("option --limit needs a value", P(NULL, "list", "--limit"), err);
  refused("option -o needs a file name", P(NULL, "fetch", "3", "-o"), err);
  refused("unknown option '--bogus'", P(NULL, "list", "--bogus"), err);
  /* The nearest known name, for flags (a value given with '=' aside) and
  ** commands; none when nothing is near. */
  refused("unknown option '--limti' (did you mean \"--limit\"?)", P(NULL, "list", "--limti", "3"), err);
  refused("unknown option '--stat=queued' (did you mean \"--state\"?)", P(NULL, "list", "--stat=queued"), err);
  refused("unknown command 'lsit' (did you mean \"list\"?)", P(NULL, "lsit"), err);
  CHECK(strstr((P(NULL, "list", "--bogus"), err), "did you mean") == NULL);
  refused("--priority must be an integer from -100 to 100, got 'high'", P(NULL, "submit", "f", "--priority", "high"), err);
  refused("--priority must be an integer from -100 to 100, got '101'", P(NULL, "submit", "f", "--priority=101"), err);
  refused("--priority does not apply", P(NULL, "list", "--priority", "1"), err);
  refused("--created-after must be a UTC time YYYY-MM-DDTHH:MM:SSZ, got 'yesterday'",
          P(NULL, "list", "--created-after", "yesterday"), err);
  refused("--created-before must be a UTC time", P(NULL, "list", "--created-before", "2026-12-22T04:00:00"), err);
  refused("--created-after does not apply", P(NULL, "status", "3", "--created-after", "2026-12-22T04:00:00Z"), err);
  refused("must start with http:// or https://", P(NULL, "--server", "127.0.0.1:8080", "list"), err);
  refused("must start with http://", P("ftp://x", "list"), err);
  refused("name a host", P(NULL, "--server", "http://", "list"), err);
  refused("option --socket needs a value", P(NULL, "list", "--socket"), err);
  refused("--socket needs a socket path", P(NULL, "--socket=", "list"), err);
}

static void test_job_id(void) {
  long long id = 0;
  CHECK_INT(ctl_parse_job_id("1", &id), 0);
  CHECK_INT(id, 1);
  CHECK_INT(ctl_parse_job_id("9007199254740992", &id), 0); /* 2^53 */
  CHECK_INT(ctl_parse_job_id("9007199254740993", &id), -1);
  CHECK_INT(ctl_parse_job_id("", &id), -1);
  CHECK_INT(ctl_parse_job_id("+5", &id), -1);
  CHECK_INT(ctl_parse_job_id("5 ", &id), -1);
  CHECK_INT(ctl_parse_job_id("0x10", &id), -1);
}

static void test_usage_text(void) {
  const char *u = ctl_usage_text();
  /* the documented exit codes scripts rely on */
  CHECK_HAS(u, "  0  success");
  CHECK_HAS(u, "  1  the job failed");
  CHECK_HAS(u, "  3  the job was cancelled");
  CHECK_HAS(u, "  4  usage error");
  CHECK_HAS(u, "  5  connection error");
  CHECK_HAS(u, "  6  HTTP error");
  CHECK_HAS(u, "CREEPD_URL");
  CHECK_HAS(u, "CREEPD_SOCKET");
}

int main(void) {
  test_commands();
  test_global_options();
  test_refused();
  test_job_id();
  test_usage_text();
  return check_report("test_cli");
}
