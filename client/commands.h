/*
** commands: one function per creepctl subcommand (commands.c; fetch, with
** its temporary-file handling, in fetch.c).  Each returns the process exit
** status (exit_codes.h).
*/
#ifndef CTL_COMMANDS_H
#define CTL_COMMANDS_H

#include <signal.h>
#include <stdio.h>

#include "api.h"
#include "cli.h"

typedef struct ctl_ctx {
  ctl_client client;
  const ctl_args *args;
  FILE *out;
  volatile sig_atomic_t *interrupted;
} ctl_ctx;

int ctl_cmd_submit(ctl_ctx *ctx);
int ctl_cmd_list(ctl_ctx *ctx);
int ctl_cmd_status(ctl_ctx *ctx);
int ctl_cmd_wait(ctl_ctx *ctx);
int ctl_cmd_cancel(ctl_ctx *ctx);
/* DELETE /v1/jobs/ID?purge=true. */
int ctl_cmd_purge(ctl_ctx *ctx);
int ctl_cmd_result(ctl_ctx *ctx);
int ctl_cmd_fetch(ctl_ctx *ctx);
int ctl_cmd_health(ctl_ctx *ctx);
/* user add|list|revoke|token (users.c). */
int ctl_cmd_user(ctl_ctx *ctx);

/* Dispatches on ctx->args->command. */
int ctl_run_command(ctl_ctx *ctx);

#endif
