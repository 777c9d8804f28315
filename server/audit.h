/*
** audit: the record of every state-changing request (every method but GET
** and HEAD, refused ones included): who (the user, or none when the token
** was refused), from where, its request id, what, and the outcome.  Kept
** in the store's `audit` table and logged as one line; docs/daemon.md,
** "Audit".
*/
#ifndef CREEPD_AUDIT_H
#define CREEPD_AUDIT_H

#include <stdint.h>

#include "users.h"

typedef struct audit_entry {
  const user_info *user;   /* NULL: not authenticated */
  const char *client;      /* address of the peer, "" if unknown */
  const char *request_id;
  const char *method, *path;
  int status;
  const char *outcome;     /* "ok", or the error code answered */
  int64_t job_id;          /* the job created or acted on; 0: none */
} audit_entry;

/* 1 for the methods that are audited. */
int audit_wanted(const char *method);
/* Stores and logs e; a failure to store is logged, never answered. */
void audit_record(const audit_entry *e);

#endif
