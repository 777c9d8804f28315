/*
** users: `creepctl user add|list|revoke|token` (admins), over the API's
** /v1/users routes.  A new token goes to stdout alone (so that
** `creepctl user add bob > bob.token` keeps it), the words to stderr, as
** `creepd user` does.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "commands.h"
#include "exit_codes.h"

static const char *str(const json_t *o, const char *key) {
  const char *s = json_string_value(json_object_get(o, key));
  return s ? s : "";
}

static int print_list(ctl_ctx *ctx, const json_t *doc) {
  const json_t *users = json_object_get(doc, "users");
  size_t i;
  const json_t *u;
  fprintf(ctx->out, "%-32s %-5s %-7s %s\n", "NAME", "ADMIN", "TOKEN", "CREATED");
  json_array_foreach(users, i, u)
    fprintf(ctx->out, "%-32s %-5s %-7s %s\n", str(u, "name"),
            json_is_true(json_object_get(u, "admin")) ? "yes" : "no",
            json_is_true(json_object_get(u, "active")) ? "active" : "revoked", str(u, "created_at"));
  return CTL_EXIT_OK;
}

static int print_token(ctl_ctx *ctx, const json_t *doc, const char *what) {
  fprintf(ctx->client.err, "creepctl: %s %s; its token (shown only now):\n", what, str(doc, "name"));
  fprintf(ctx->out, "%s\n", str(doc, "token"));
  return CTL_EXIT_OK;
}

/* The request of each subcommand: method, path, body. */
static void request_of(const ctl_args *a, const char **method, char *path, size_t n,
                       char *body, size_t bn) {
  body[0] = '\0';
  if (!strcmp(a->user_sub, "list")) {
    *method = "GET";
    snprintf(path, n, "/v1/users");
  } else if (!strcmp(a->user_sub, "add")) {
    *method = "POST";
    snprintf(path, n, "/v1/users");
    /* the name is checked by the server (a user name has no quote) */
    snprintf(body, bn, "{\"name\": \"%s\", \"admin\": %s}", a->user_name,
             a->admin ? "true" : "false");
  } else {
    *method = !strcmp(a->user_sub, "revoke") ? "DELETE" : "POST";
    snprintf(path, n, "/v1/users/%s%s", a->user_name,
             !strcmp(a->user_sub, "token") ? "/token" : "");
  }
}

int ctl_cmd_user(ctl_ctx *ctx) {
  const ctl_args *a = ctx->args;
  if (a->user_name && (strchr(a->user_name, '"') || strchr(a->user_name, '\\') ||
                       strchr(a->user_name, '/') || strlen(a->user_name) > 64)) {
    fprintf(ctx->client.err, "creepctl: user: '%s' is not a user name\n", a->user_name);
    return CTL_EXIT_USAGE;
  }
  const char *method;
  char path[128], body[160];
  request_of(a, &method, path, sizeof path, body, sizeof body);
  json_t *doc = NULL;
  char *raw = NULL;
  int code = ctl_api_call(&ctx->client, method, path, body[0] ? body : NULL, strlen(body), &doc,
                          &raw, 0);
  if (code) return code;
  if (a->json) fprintf(ctx->out, "%s", raw ? raw : "");
  else if (!strcmp(a->user_sub, "list")) code = print_list(ctx, doc);
  else if (!strcmp(a->user_sub, "add")) code = print_token(ctx, doc, "added");
  else if (!strcmp(a->user_sub, "token")) code = print_token(ctx, doc, "a new token for");
  else fprintf(ctx->out, "user %s: revoked\n", str(doc, "name"));
  json_decref(doc);
  free(raw);
  return code;
}
