/*
** auth: who is calling, and what they may see (docs/daemon.md, "Users and
** tokens").  Every /v1 request but GET /v1/health carries
** `Authorization: Bearer TOKEN`; http.c resolves it once per request, and
** api.c refuses the request (401, 403) before any handler runs.
**
** A job or packing is readable by its owner, by admins, and (jobs) by
** everyone once shared; only its owner or an admin changes it.  The rules
** are here, in one place; the handlers and the resolvers of references
** (another job's profile, a packing id) ask them.
*/
#ifndef CREEPD_AUTH_H
#define CREEPD_AUTH_H

#include <stdint.h>

#include "users.h"

typedef enum {
  AUTH_OK = 0,
  AUTH_MISSING,  /* no Authorization header */
  AUTH_BAD,      /* not "Bearer TOKEN", or no user has that token */
  AUTH_ERROR     /* the store could not be read */
} auth_result;

/* Resolves an Authorization header value (NULL: absent) to its user. */
auth_result auth_resolve(const char *authorization, user_info *out);
/* 1 if a query parameter carries a token (access_token=, token=, or any
** value of a token's form): such requests are refused, since URLs end up
** in logs, shell histories and proxies. */
int auth_query_has_token(const char *key, const char *value);

int auth_can_read(const user_info *caller, int64_t owner_id, int shared);
int auth_can_change(const user_info *caller, int64_t owner_id);

/* The caller of the request this thread is answering, for code that
** resolves references on the caller's behalf below the handlers (the
** kinds' validation calls back into the daemon).  NULL on threads that
** answer no request (workers: what they run was checked at submission). */
void auth_set_current(const user_info *caller);
const user_info *auth_current(void);

#endif
