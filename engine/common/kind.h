/*
** cr_kind: the small interface every job kind implements.
**
** A kind turns a spec's params into a validated, canonical, fully-defaulted
** params object (the form stored with the job and hashed), and runs validated
** params: it writes the full arrays to an HDF5 file at h5_path (the caller
** writes to a temporary name and renames it into place) and returns the JSON
** summary.  Beside those two, a kind declares everything the daemon and
** creepctl need to know about it: its SQL tables (with their own versioned
** migrations), where its summary row and per-item rows come from, how many
** worker slots it can use, its readable summary for creepctl, what of its
** result directory the daemon keeps after a success, and its settings from
** the daemon's config.  The daemon, `creepd run`, creepctl and the tests
** reach every kind through this table and walk what it declares, so adding a
** kind is one new adapter file plus one registry line (server/kinds.c).
*/
#ifndef CR_KIND_H
#define CR_KIND_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

#include "cr_error.h"
#include "run_ctx.h"

/* Services the host (the daemon) lends a kind; NULL where it has none. */
typedef struct cr_kind_host {
  /* Stored inputs named by id (the daemon's packings, "pk-0001") -> a
  ** readable file.  Returns 0 and writes path (NUL-terminated, at most
  ** path_size bytes), or -1 with err set (its field may be left empty for
  ** the kind to fill); -1 with err unset: no such id. */
  int (*resolve_input)(void *user, const char *id, char *path, size_t path_size,
                       cr_error *err);
  void *user;
} cr_kind_host;

typedef struct cr_spec_opts {
  /* `creepd run` may read files named in a spec (relative to base_dir); the
  ** daemon never lets a request name a server path, so it passes 0. */
  int allow_paths;
  const char *base_dir;
  /* The kind's own settings (from its configure(); NULL: its defaults) and
  ** the host's services; the registry fills both (server/submission.c). */
  const void *config;
  const cr_kind_host *host;
} cr_spec_opts;

/* ---- SQL: the kind's tables and where their values come from ---------- */

/* One migration of the kind's own tables.  Versions count from 1 per kind
** and each runs once, in its own transaction (never edit a released one:
** append).  store_version: the store migration that created the same
** tables before kinds owned them (0: none), so that a database the old
** store built is taken as having it already. */
typedef struct cr_kind_migration {
  int version;
  const char *description;
  const char *sql;
  int store_version;
} cr_kind_migration;

/* Where a column's value comes from: a dotted path ("a.b.c") in the
** canonical params or the result; for per-item rows, in the item (an element
** of the rowset's items array), the item's index in its series, or element
** [index] of an array at a path in the item.  Anything but a number, string
** or boolean becomes NULL. */
typedef enum {
  CR_COL_PARAMS,
  CR_COL_RESULT,
  CR_COL_ITEM,
  CR_COL_INDEX,
  CR_COL_SERIES
} cr_col_source;

typedef struct cr_kind_column {
  const char *name;      /* SQL column */
  cr_col_source source;
  const char *path;      /* NULL for CR_COL_INDEX */
} cr_kind_column;

/* Per-item rows: one per element of the result's array at items; with
** series set, one per element of the item's array at series (items that
** lack it give none). */
typedef struct cr_kind_rowset {
  const char *table;
  const char *items;
  const char *series;    /* NULL: one row per item */
  const cr_kind_column *cols;
  size_t n_cols;
} cr_kind_rowset;

typedef struct cr_kind_tables {
  const cr_kind_migration *migrations;
  size_t n_migrations;
  const char *summary_table;          /* one row per finished job; NULL: none */
  const cr_kind_column *summary_cols; /* CR_COL_PARAMS or CR_COL_RESULT */
  size_t n_summary_cols;
  const cr_kind_rowset *rowsets;
  size_t n_rowsets;
} cr_kind_tables;

/* What the host keeps of a successful job's result directory, offered by
** the kind's after_success hook. */
typedef struct cr_kind_keep {
  /* file_name (in the result directory) becomes one of the host's packings,
  ** committed with the job's success.  0, or -1 if it is not kept. */
  int (*packing)(void *user, const char *file_name);
  void *user;
} cr_kind_keep;

/* A params member that may name another job to start from instead of
** holding the data: {"type": "job", "job_id": N}.  Only the host knows jobs,
** so it replaces the member, before validate(), with {"type":
** resolved_type, key: the array at dataset of job N's HDF5 result}; job N
** must be a succeeded job of the same kind.  The job keeps the spec as
** submitted, its canonical params (and hash) carry the data. */
typedef struct cr_kind_job_ref {
  const char *member;        /* in params: "initial" */
  const char *dataset;       /* in job N's result: "/final/z_m" */
  const char *resolved_type; /* "profile" */
  const char *key;           /* "z_m" */
  const char *what;          /* the member's data, for messages: "profile" */
} cr_kind_job_ref;

typedef struct cr_kind {
  const char *name;
  /* params: the spec's "params" (may be NULL); preset: the spec's "preset" or
  ** NULL.  Returns a new reference to canonical params, or NULL with *err
  ** naming the field ("params.x.y"). */
  json_t *(*validate)(const json_t *params, const char *preset,
                      const cr_spec_opts *opts, cr_error *err);
  /* Runs canonical params.  On success returns 0, *result is a new reference
  ** and h5_path holds a complete HDF5 file.  On failure returns the cr_code
  ** and may leave a partial file at h5_path for the caller to delete. */
  int (*run)(const json_t *params, const cr_run_ctx *ctx, const char *h5_path,
             json_t **result, cr_error *err);

  /* Every member below may be NULL/zero. */

  /* Its SQL tables, summary row and per-item rows. */
  const cr_kind_tables *tables;
  /* How many independent parts of a job (canonical params) can run at once,
  ** each on a worker slot of its own (a sweep's angle runs); handed to run()
  ** as ctx->threads.  NULL: one slot. */
  int (*units)(const json_t *params);
  /* creepctl's readable summary of a result (an object).  NULL: creepctl
  ** prints the JSON. */
  void (*format_result)(const json_t *result, FILE *out);
  /* After a whole success, before it is committed: offers files of the
  ** result directory to keep (a sweep's prepared packing). */
  void (*after_success)(const json_t *result, const cr_kind_keep *keep);
  /* Reads the host's settings (a JSON object of the daemon's config keys;
  ** NULL: none) into a config of the kind's own, handed back as
  ** cr_spec_opts.config and cr_run_ctx.config.  May write one line for the
  ** log into note.  NULL with err set: the settings are refused. */
  void *(*configure)(const json_t *settings, char *note, size_t note_size,
                     cr_error *err);
  void (*config_free)(void *config);
  /* A params member that may start from another job's result. */
  const cr_kind_job_ref *job_ref;
} cr_kind;

#endif
