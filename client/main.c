/*
** creepctl: the command-line client of creepd (usage in cli.c, exit codes in
** exit_codes.h).  main only wires the pieces: parse, connect, dispatch.
*/
#include <curl/curl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "exit_codes.h"
#include "http.h"
#include "token.h"

static volatile sig_atomic_t interrupted;

static void on_sigint(int sig) {
  (void)sig;
  interrupted = 1;
}

/* SIGINT only sets a flag (no SA_RESTART, so sleeps wake up): a wait then
** stops cleanly, restoring the terminal, and says the job goes on. */
static void install_sigint(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
}

int main(int argc, char **argv) {
  ctl_args args;
  char err[512];
  int code = ctl_args_parse(argc, argv, getenv("CREEPD_URL"), &args, err, sizeof err);
  if (code) {
    fprintf(stderr, "creepctl: %s\nTry 'creepctl --help'.\n", err);
    return code;
  }
  if (args.help) { fputs(ctl_usage_text(), stdout); return CTL_EXIT_OK; }
  if (args.version) { printf("creepctl 0.1.0 (%s)\n", curl_version()); return CTL_EXIT_OK; }
  if (curl_global_init(CURL_GLOBAL_DEFAULT) != CURLE_OK) {
    fprintf(stderr, "creepctl: libcurl failed to initialise\n");
    return CTL_EXIT_LOCAL;
  }
  if (!args.socket) {
    const char *env = getenv("CREEPD_SOCKET");
    if (env && *env) args.socket = env;
  }
  char token[256] = "";
  /* On the socket the kernel names the caller: no token is looked for. */
  if (!args.socket &&
      ctl_token_find(args.token, getenv("CREEPD_TOKEN"), getenv("HOME"), token, sizeof token,
                     err, sizeof err) < 0) {
    fprintf(stderr, "creepctl: %s\n", err);
    curl_global_cleanup();
    return CTL_EXIT_LOCAL;
  }
  install_sigint();
  ctl_ctx ctx = {.client = {.http = ctl_http_new(args.server), .err = stderr},
                 .args = &args, .out = stdout, .interrupted = &interrupted};
  if (!ctx.client.http) {
    fprintf(stderr, "creepctl: libcurl could not make a handle\n");
    code = CTL_EXIT_LOCAL;
  } else {
    ctl_http_set_token(ctx.client.http, token);
    /* $CREEPD_CACERT: the CA (or self-signed certificate) of an https server */
    if (ctl_http_set_socket(ctx.client.http, args.socket) < 0) {
      fprintf(stderr, "creepctl: the socket path %s is too long\n", args.socket);
      code = CTL_EXIT_USAGE;
    } else if (ctl_http_set_cacert(ctx.client.http, getenv("CREEPD_CACERT")) < 0) {
      fprintf(stderr, "creepctl: $CREEPD_CACERT is too long\n");
      code = CTL_EXIT_USAGE;
    } else {
      code = ctl_run_command(&ctx);
    }
  }
  memset(token, 0, sizeof token);
  ctl_http_free(ctx.client.http);
  curl_global_cleanup();
  if (fflush(stdout) != 0 && code == CTL_EXIT_OK) code = CTL_EXIT_LOCAL;
  return code;
}
