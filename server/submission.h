/*
** submission: the envelope every job spec shares, checked the same way for
** POST /v1/jobs and `creepd run`:
**     {"kind", "name"?, "priority"?, "reuse"?, "shared"?, "preset"?, "params"?,
**      "after"?}
** then the kind's own validation of params, giving canonical params and the
** spec hash.  Errors name the field ("priority", "params.flux_law.beta").
*/
#ifndef CREEPD_SUBMISSION_H
#define CREEPD_SUBMISSION_H

#include <jansson.h>
#include <stdint.h>

#include "cr_error.h"
#include "kind.h"

#define SUBMISSION_NAME_MAX_CHARS 200
#define SUBMISSION_AFTER_MAX 64

/* One "after" entry: an existing job's id, or (id 0) the element index of
** the same array submission. */
typedef struct submission_dep {
  int64_t id;
  size_t index;
} submission_dep;

typedef struct submission {
  const cr_kind *kind;
  char *name;          /* NULL: no name */
  int priority;        /* -100..100, higher first */
  int reuse;
  int shared;          /* readable by every user (docs/daemon.md) */
  json_t *params;      /* canonical params, own reference */
  char spec_hash[65];
  /* "after": the jobs to wait for (docs/daemon.md, "Dependencies"); the
  ** API checks array indexes and the store the ids. */
  submission_dep after[SUBMISSION_AFTER_MAX];
  size_t n_after;
} submission;

/* via_http: refuse CLI-only kinds.  On success fills *out (free with
** submission_free) and returns 0; else -1 with *err set. */
int submission_validate(const json_t *spec, int via_http,
                        const cr_spec_opts *opts, submission *out,
                        cr_error *err);
void submission_free(submission *s);

#endif
