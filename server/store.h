/*
** store: the job queue and results index in SQLite (DATA_DIR/creepd.db).
**
** WAL mode, busy_timeout, one connection per thread (opened on first use,
** closed when the thread exits), BEGIN IMMEDIATE for every write so that
** writers wait on the busy handler instead of failing on lock upgrade.  A job
** row is committed before its 201 is sent, so kill -9 loses no accepted job.
** Functions return -1 on a database error (logged), otherwise as documented.
*/
#ifndef CREEPD_STORE_H
#define CREEPD_STORE_H

#include <jansson.h>
#include <stddef.h>
#include <stdint.h>

#include "cr_error.h"

typedef enum {
  JOB_QUEUED = 0,
  JOB_RUNNING,
  JOB_SUCCEEDED,
  JOB_FAILED,
  JOB_CANCELLED,
  JOB_STATE_COUNT
} job_state;

const char *job_state_name(job_state s);
int job_state_parse(const char *name); /* -1 if unknown */

typedef struct job_row {
  int64_t id;
  char kind[64];
  char *name;               /* NULL: none */
  int priority;
  job_state state;
  double progress_fraction;
  char progress_message[256];
  int has_eta;
  double eta_s;
  int cancel_requested;
  int attempts;
  int64_t created_at_ms, started_at_ms, finished_at_ms; /* 0: null */
  char spec_hash[65];
  char error_code[64];      /* "" when no error */
  char *error_message;
  char error_field[256];
  int64_t reused_from;      /* 0: null */
  char *result_dir;         /* relative to the data dir; NULL until succeeded */
  char result_sha256[65];
  char *progress_detail;    /* JSON object text of the kind's detail, or NULL */
  int64_t owner_id;         /* users.id; 0: none (rows from before users) */
  int shared;               /* readable by every user */
  char owner[40];           /* the owner's name; "" when none */
  int purge_pending;        /* a purge is under way (store_purge_begin) */
  int64_t purged_at_ms;     /* a tombstone: its result was purged; 0: not */
  char *spec;               /* JSON text; only with full */
  char *params;             /* JSON text; only with full */
  char *after;              /* JSON array of the ids it runs after; only with full */
  int64_t queue_position;   /* set by the API for a queued job; 0: none */
} job_row;

void job_row_free(job_row *r);

/* Called after each committed change of a job's row (submission, claim,
** progress, end, cancel, requeue, recovery), with its id, on the thread
** that made it; the GET /v1/events stream is fed this way (job_events.c). */
typedef void (*store_job_observer)(int64_t job_id);
void store_set_job_observer(store_job_observer fn);

/* Opens (creating) the database, sets WAL and applies migrations up to
** max_version (0: all).  Call once, before other threads use the store. */
int store_open(const char *db_path, int sync_full, int max_version, char *err,
               size_t errlen);
/* Closes the calling thread's connection (threads that exit close theirs). */
void store_thread_done(void);
/* A connection opened while the data directory could not be written is
** read-only for good (SQLite's fallback): drops it, so that the thread's
** next call opens a writable one.  Only where no statement of the thread's
** is in use (the start of a request, a worker's or retry loop's turn). */
void store_thread_refresh(void);
void store_close(void);
int store_schema_version(void);

/* Quotas (store_quota.c; docs/daemon.md, "Quotas and back-pressure").
** Each limit is 0 for none. */
typedef enum {
  QUOTA_QUEUED_JOBS = 0,       /* the owner's queued jobs */
  QUOTA_STORED_BYTES,          /* the owner's results and uploaded packings */
  QUOTA_SUBMISSIONS_PER_MINUTE,
  QUOTA_COUNT,
  QUOTA_GLOBAL_QUEUE = QUOTA_COUNT /* every owner's queued jobs (a refusal only) */
} quota_kind;

typedef struct store_quota {
  int64_t limit[QUOTA_COUNT];
  int64_t global_queued;
} store_quota;

typedef struct store_refusal {
  quota_kind which;
  int64_t limit;
  int64_t used;
  int retry_after_s; /* a rate: when a slot of its window frees; 0: not known */
} store_refusal;

/* "queued_jobs", "stored_bytes", "submissions_per_minute", "max_queued_jobs". */
const char *quota_name(quota_kind k);
/* The quota_kind of a per-user limit's name; -1 if none. */
int quota_parse(const char *name);
/* The owner's overrides: have[k] = 1 and value[k] set for each. */
int store_user_limits(int64_t owner_id, int have[QUOTA_COUNT], int64_t value[QUOTA_COUNT]);
/* Sets (value >= 0) or removes (value < 0) an override; 0 done. */
int store_user_limit_set(int64_t owner_id, quota_kind k, int64_t value);
/* Each user's queued and running jobs (users with none left out; by
** name); owner_id 0: every user, else that one.  *out malloc'd. */
typedef struct store_user_count {
  char name[40];
  int64_t queued, running;
} store_user_count;
int store_user_counts(int64_t owner_id, store_user_count **out, size_t *n);
/* The owner's stored bytes (results and uploads). */
int store_user_stored_bytes(int64_t owner_id, int64_t *bytes);

/* One "after" entry of a new job: an existing job (id > 0), or (id 0) the
** element index of the same submission. */
typedef struct store_dep {
  int64_t id;
  size_t index;
} store_dep;

typedef struct store_new_job {
  const char *kind;
  const char *name;     /* may be NULL */
  int priority;
  const char *spec;     /* as submitted, JSON text */
  const char *params;   /* canonical JSON text */
  const char *spec_hash;
  int64_t owner_id;     /* users.id; 0: none (store tests) */
  int shared;
  /* reuse: 1 takes any identical job (an admin's submission), 0 only the
  ** owner's own and shared ones. */
  int reuse_any;
  const char *request_id; /* the request that made it (log lines); may be NULL */
  /* Checked in the insert's transaction, so that concurrent submissions
  ** cannot overrun them; NULL: none.  Over one, nothing is inserted, the
  ** insert returns 2 and *refusal says which. */
  const store_quota *quota;
  store_refusal *refusal;
  /* Only store_insert_batch reads these: answer from an identical job
  ** (as store_insert_reused), and the jobs to wait for. */
  int reuse;
  const store_dep *after;
  size_t n_after;
} store_new_job;

/* Inserts a queued job; *id set, and *row (if non-NULL; read with full, in
** the same transaction, so it is the job as accepted).  0 on success, 2
** over a quota. */
int store_insert_job(const store_new_job *j, int64_t *id, job_row *row);
/* If a succeeded job with this hash exists, inserts a succeeded job sharing
** its result and returns 1 (*id and *row set as above); 0 if none (nothing
** inserted), 2 over a quota. */
int store_insert_reused(const store_new_job *j, int64_t *id, job_row *row);

/* Why store_insert_batch refused (3): element job's after[dep] names
** after_id, which is in state ("failed", "cancelled"; "" when there is no
** such job or the submitter may not read it).  For a quota (2), job. */
typedef struct store_batch_refusal {
  size_t job, dep;
  int64_t after_id;
  char state[16];
} store_batch_refusal;

/* Inserts n jobs in one transaction, all or none: each queued, or with
** reuse answered by an identical succeeded job (reused[i] = 1).  Each one's
** after[] become job_deps rows; one that waits for a job not yet succeeded
** is queued with blocked > 0 and out of the pick until they have.  ids[i]
** and rows[i] (if rows) set.  0 stored; 2 over a quota; 3 a dependency
** refused; -1 error (*why says which element for 2 and 3). */
int store_insert_batch(const store_new_job *js, size_t n, int64_t *ids, int *reused,
                       job_row *rows, store_batch_refusal *why);

/* 1 found, 0 no such job. */
int store_get_job(int64_t id, int full, job_row *out);

typedef struct store_list_query {
  int state;          /* -1: any */
  const char *kind;   /* NULL: any */
  int64_t before_id;  /* 0: from the newest */
  int limit;
  int64_t owner_id;   /* 0: every owner's */
  const char *name_prefix;  /* NULL: any name (a prefix never matches no name) */
  int64_t created_after_ms;  /* created_at >= this; 0: no bound */
  int64_t created_before_ms; /* created_at < this; 0: no bound */
} store_list_query;

/* Newest first; *rows malloc'd (free each with job_row_free, then free);
** *more = 1 if rows beyond the page exist. */
int store_list_jobs(const store_list_query *q, job_row **rows, size_t *n,
                    int *more);

typedef enum {
  CANCEL_NOT_FOUND = 0,
  CANCEL_DONE,       /* was queued, now cancelled */
  CANCEL_REQUESTED,  /* running; the worker will stop it */
  CANCEL_CONFLICT    /* already finished */
} cancel_outcome;
int store_cancel(int64_t id, cancel_outcome *outcome);

typedef struct job_claim {
  int64_t id;
  char kind[64];
  char *params;  /* malloc'd JSON text */
  int attempts;
  char request_id[72]; /* of the request that made the job; "" if none */
  int owner_slots;     /* slots the job's owner held before this claim */
} job_claim;
/* Takes the next queued job and marks it running, holding one slot.  Fair
** share: the job comes from the owner holding the fewest slots of running
** jobs (owners below user_slot_cap only, when it is > 0); within an owner,
** by priority, then age; between owners holding as many, by priority,
** then age.  1 claimed, 0 none may start. */
int store_claim_next(int user_slot_cap, job_claim *out);
/* The slots a running job holds (a sweep granted several). */
int store_job_slots(int64_t id, int slots);

int store_progress(int64_t id, double fraction, const char *message,
                   int has_eta, double eta_s);
/* The same, with a kind's detailed progress (JSON object text, e.g. a
** sweep's per-angle state; NULL clears it), served in progress. */
int store_progress_detail(int64_t id, double fraction, const char *message,
                          int has_eta, double eta_s, const char *detail);

/* A row for one of the *_summaries tables, inserted with the success. */
#define SUMMARY_MAX_COLS 48
typedef struct store_summary {
  const char *table;     /* NULL: none */
  size_t n;
  const char *cols[SUMMARY_MAX_COLS];
  json_t *vals[SUMMARY_MAX_COLS]; /* number, string, boolean or null; owned */
} store_summary;
void store_summary_clear(store_summary *s);

/* Rows of a per-item table (one row per angle, per angle and bin, ...),
** inserted with the success.  Values are pulled through value() so that a
** table of 10^5 rows needs no copy of the result; job_id is added first. */
typedef enum { SV_NULL = 0, SV_INT, SV_REAL, SV_TEXT } store_value_type;
typedef struct store_value {
  store_value_type type;
  long long i;
  double d;          /* NaN is stored as NULL */
  const char *s;     /* borrowed */
} store_value;
typedef struct store_rowset {
  const char *table;
  size_t n_cols;
  const char *const *cols;
  size_t n_rows;
  void (*value)(const void *src, size_t row, size_t col, store_value *out);
  const void *src;
} store_rowset;

/* A packing (POST /v1/packings, or one a job prepared), for the packings
** table; ids are "pk-" and the row number, zero-padded to 4 digits. */
#define PACKING_ID_MAX 32
typedef struct store_packing {
  int64_t id;                /* set by the store */
  char source[16];           /* "upload" or "sweep" */
  int64_t job_id;            /* the job that prepared it; 0: none */
  char format[16];           /* as received: "hdf5" or "lammps-data" */
  char path[256];            /* the HDF5 file, relative to the data dir */
  long long grains, mobile_grains;
  double box_lo_m[3], box_hi_m[3];
  double d_min_m, d_max_m, d_mean_m;
  long long bytes;           /* of the stored HDF5 file */
  char sha256[65];
  int64_t created_at_ms;     /* set by the store */
  int64_t owner_id;          /* 0: the owner of job_id (a sweep's packing) */
  char side_walls[8];        /* "none", "flat", "rough"; "": not known */
} store_packing;

/* What a success commits besides the job row, all in one transaction. */
typedef struct store_success {
  const store_summary *summary;   /* may be NULL */
  const store_rowset *rowsets;
  size_t n_rowsets;
  store_packing *packing;         /* may be NULL; its id is set */
  int64_t result_bytes;           /* what the result directory holds */
} store_success;

int store_finish_succeeded(int64_t id, const char *result_dir,
                           const char *sha256, const store_summary *summary);
int store_finish_succeeded_ex(int64_t id, const char *result_dir,
                              const char *sha256, const store_success *x);
int store_finish_failed(int64_t id, const cr_error *err);
int store_finish_cancelled(int64_t id);
/* Cancelled, keeping the partial result the kind wrote (the angles of a
** sweep that finished); x as for a success. */
int store_finish_cancelled_partial(int64_t id, const char *result_dir,
                                   const char *sha256, const store_success *x);
/* A job stopped by shutdown goes back to the queue (or to cancelled if a
** cancel was asked for meanwhile); the attempt does not count. */
int store_requeue_interrupted(int64_t id);

/* Start-up recovery of jobs left `running` by a crash or a hard stop.  For
** each, clean(job_id, user) is called first (to remove its temporary
** files); then the job is re-queued, or cancelled if a cancel was
** pending, or failed once it has been interrupted max_attempts times.
** Returns the number of jobs recovered. */
typedef void (*store_clean_fn)(int64_t job_id, void *user);
int store_recover_running(int max_attempts, store_clean_fn clean, void *user);

/* Packings (store_packings.c).  Inserts p (id and created_at set) and,
** inside the same transaction, calls place(user, id, p) to put the file
** where p->path says (it may set p->path); a failing place rolls back.
** 0 on success. */
typedef int (*store_place_fn)(void *user, int64_t id, store_packing *p);
int store_packing_insert(store_packing *p, store_place_fn place, void *user);
/* 1 found, 0 none. */
int store_packing_get(int64_t id, store_packing *out);
/* The packing a job prepared (job_id), 1 found, 0 none. */
int store_packing_of_job(int64_t job_id, store_packing *out);
/* each(user, p) for every packing stored before side_walls was recorded
** (NULL in the column); how many, or -1.  Then set_walls fills one in. */
typedef void (*store_packing_fn)(void *user, const store_packing *p);
int store_packings_without_walls(store_packing_fn each, void *user);
int store_packing_set_walls(int64_t id, const char *walls);
void store_packing_id_text(int64_t id, char out[PACKING_ID_MAX]);
/* 1 if s is a packing id ("pk-0001"; exactly the form id_text writes). */
int store_packing_id_parse(const char *s, size_t n, int64_t *id);

/* Purges (store_purge.c; the files are server/purge.c's).  A purge is two
** transactions: begin marks the job (purge_pending), after which it reads
** as absent and the purge is decided; finish deletes its rows (its own
** row with PURGE_DELETE; PURGE_TOMBSTONE keeps that row, without result,
** with purged_at).  Between them the caller moves the files away. */
typedef enum { PURGE_DELETE = 1, PURGE_TOMBSTONE = 2 } purge_mode;
typedef enum {
  PURGE_BEGUN = 0,
  PURGE_NOT_FOUND,     /* no such job (or one being purged) */
  PURGE_NOT_FINISHED,  /* queued or running */
  PURGE_REUSED,        /* another job's result is this one's files */
  PURGE_ALREADY        /* a tombstone, and PURGE_TOMBSTONE asked */
} purge_outcome;
/* *reused_by: the job that reuses it (PURGE_REUSED). */
int store_purge_begin(int64_t id, purge_mode mode, purge_outcome *out, int64_t *reused_by);
int store_purge_finish(int64_t id);
/* Jobs whose purge has begun; *ids malloc'd. */
int store_purge_pending(int64_t **ids, size_t *n);
/* Up to limit finished jobs, finished before cutoff_ms, neither purged
** nor reused by a job that is not; *ids malloc'd, oldest first. */
int store_retention_due(int64_t cutoff_ms, int limit, int64_t **ids, size_t *n);
/* An uploaded packing: begin (1 begun, 0 no such upload, *path set) and
** finish (the row deleted), as for a job. */
int store_packing_purge_begin(int64_t id, char path[256]);
int store_packing_purge_finish(int64_t id);
/* Uploaded packings whose purge has begun; *ids malloc'd. */
int store_packing_purge_pending(int64_t **ids, size_t *n);

/* Jobs per state. */
int store_count_by_state(int64_t counts[JOB_STATE_COUNT]);
int store_queue_depth(int64_t *depth);
/* Where a queued job stands: 1 + the queued jobs (everyone's) ahead of it
** in priority-then-age order, through the queue's index.  Fair share may
** start another user's job first, so it is where the job stands, not a
** promise.  *position = 0 when the job is not queued. */
int store_queue_position(int64_t id, int64_t *position);

#endif
