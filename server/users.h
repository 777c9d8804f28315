/*
** users: the users table of the store (docs/daemon.md, "Users and tokens"):
** who may call the API, whether they are an admin, and the SHA-256 of each
** one's current token (never the token).  A user without a token (revoked)
** cannot authenticate until `creepd user token NAME` gives them a new one.
** Functions return -1 on a database error (logged).
*/
#ifndef CREEPD_USERS_H
#define CREEPD_USERS_H

#include <stddef.h>
#include <stdint.h>

#include "token.h"

#define USER_NAME_MAX 32

typedef struct user_info {
  int64_t id;
  char name[USER_NAME_MAX + 1];
  int admin;
  int has_token;          /* 0: revoked */
  int64_t created_at_ms;
  int64_t revoked_at_ms;  /* 0: never */
} user_info;

/* 1 if name is a user name: ^[a-z_][a-z0-9_-]{0,31}$ (a Unix login name). */
int users_name_valid(const char *name);
/* Adds a user with a new token (written to token).  0 added, 1 the name is
** taken. */
int users_add(const char *name, int admin, char token[TOKEN_LEN + 1]);
/* Replaces the user's token by a new one.  0 done, 1 no such user. */
int users_new_token(const char *name, char token[TOKEN_LEN + 1]);
/* Removes the user's token.  0 done, 1 no such user. */
int users_revoke(const char *name);
/* Every user, by id; *out malloc'd. */
int users_list(user_info **out, size_t *n);
int users_count(int64_t *n);
/* The user whose current token is token[0..n): 1 found, 0 none. */
int users_find_by_token(const char *token, size_t n, user_info *out);
/* 1 found, 0 none. */
int users_find_by_name(const char *name, user_info *out);
/* Gives jobs and packings that have no owner (rows from before users
** existed) to the first admin; the number of rows given, 0 if none or if
** there is no admin. */
int users_adopt_orphans(void);

#endif
