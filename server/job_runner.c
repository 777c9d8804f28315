/*
** job_runner: runs a kind into a result directory (see job_runner.h).
*/
#include "job_runner.h"

#include <errno.h>
#include <dirent.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "canon.h"
#include "result_stamp.h"
#include "result_summary.h"
#include "sha256.h"

static int join(char *out, size_t n, const char *dir, const char *name) {
  int w = snprintf(out, n, "%s/%s", dir, name);
  return (w < 0 || (size_t)w >= n) ? -1 : 0;
}

static int write_json_atomic(const char *path, const json_t *v) {
  size_t len;
  char *text = canon_dump(v, 0, &len);
  if (!text) return -1;
  char *withnl = realloc(text, len + 2);
  if (!withnl) { free(text); return -1; }
  withnl[len] = '\n';
  int rc = cr_file_write_atomic(path, withnl, len + 1);
  free(withnl);
  return rc;
}

int result_run_into(const cr_kind *kind, const json_t *params,
                    const cr_run_ctx *ctx, const char *dir, int64_t job_id,
                    json_t **result, char sha256[65], cr_error *err) {
  static const atomic_int discard = 1;
  return result_run_into_partial(kind, params, ctx, dir, job_id, &discard, result, sha256,
                                 err);
}

/* What identifies the run in its file (result_stamp.h). */
typedef struct provenance {
  const cr_kind *kind;
  const json_t *params;
  int64_t job_id;
} provenance;

/* The summary is made from result.json as read back, the form every client
** sees (canonical JSON writes 2e7 as 20000000, which reads back as an
** integer and prints as one), so that it is the text `creepctl result`
** prints; reading it back also proves the file whole. */
static int write_summary(const cr_kind *kind, const char *json_path,
                         const char *summary_path, cr_error *err) {
  json_error_t jerr;
  json_t *seen = json_load_file(json_path, 0, &jerr);
  if (!seen)
    return cr_error_set(err, CR_EIO, NULL, "cannot read back %s: %s", json_path, jerr.text);
  int rc = result_summary_write(kind, seen, summary_path);
  int saved = errno;
  json_decref(seen);
  if (rc < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot write %s: %s", summary_path,
                        strerror(saved));
  return CR_OK;
}

/* Stamps and commits the kind's file, then the JSON and its summary;
** returns CR_OK or the failure's code. */
static int commit(const provenance *pv, const char *tmp, const char *h5,
                  const char *json_path, const char *summary_path, const json_t *res,
                  char sha256[65], cr_error *err) {
  if (result_stamp_h5(tmp, pv->kind->name, pv->params, pv->job_id, err) != CR_OK)
    return (int)err->code;
  if (cr_file_commit(tmp, h5) < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot commit %s: %s", h5, strerror(errno));
  if (sha256_file_hex(h5, sha256) < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot read back %s: %s", h5, strerror(errno));
  if (write_json_atomic(json_path, res) < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot write %s: %s", json_path, strerror(errno));
  return write_summary(pv->kind, json_path, summary_path, err);
}

/* A cancelled kind left a partial result worth keeping. */
static int keeps_partial(int rc, const json_t *res, const char *tmp,
                         const atomic_int *discard) {
  return rc == CR_ECANCELLED && json_is_object(res) &&
         json_is_true(json_object_get(res, "partial")) && access(tmp, F_OK) == 0 &&
         !(discard && atomic_load(discard));
}

int result_run_into_partial(const cr_kind *kind, const json_t *params,
                            const cr_run_ctx *ctx, const char *dir, int64_t job_id,
                            const atomic_int *discard_partial, json_t **result,
                            char sha256[65], cr_error *err) {
  char h5[4096], json_path[4096], summary_path[4096], tmp[4200];
  const provenance pv = {kind, params, job_id};
  *result = NULL;
  if (join(h5, sizeof h5, dir, RESULT_H5_NAME) < 0 ||
      join(json_path, sizeof json_path, dir, RESULT_JSON_NAME) < 0 ||
      join(summary_path, sizeof summary_path, dir, RESULT_SUMMARY_NAME) < 0 ||
      cr_tmp_path_for(h5, tmp, sizeof tmp) < 0)
    return cr_error_set(err, CR_EIO, NULL, "result directory path too long: %s", dir);
  if (cr_mkdir_p(dir) < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot create %s: %s", dir, strerror(errno));

  json_t *res = NULL;
  int rc = kind->run(params, ctx, tmp, &res, err);
  if (keeps_partial(rc, res, tmp, discard_partial)) {
    cr_error cerr;
    cr_error_clear(&cerr);
    if (commit(&pv, tmp, h5, json_path, summary_path, res, sha256, &cerr) == CR_OK) {
      *result = res;
      return CR_ECANCELLED;
    }
  }
  if (rc == CR_OK && !json_is_object(res))
    rc = cr_error_set(err, CR_EINTERNAL, NULL, "kind \"%s\" returned no result object",
                      kind->name);
  if (rc == CR_OK && access(tmp, F_OK) != 0)
    rc = cr_error_set(err, CR_EINTERNAL, NULL, "kind \"%s\" wrote no HDF5 file", kind->name);
  if (rc == CR_OK) rc = commit(&pv, tmp, h5, json_path, summary_path, res, sha256, err);
  if (rc != CR_OK) {
    if (err->code == CR_OK)
      cr_error_set(err, rc ? (cr_code)rc : CR_EINTERNAL, NULL, "run failed");
    unlink(tmp);
    json_decref(res);
    return (int)err->code;
  }
  *result = res;
  return CR_OK;
}

/* Depth-first walk without global state (workers clean up concurrently). */
static int remove_tmp_under(const char *dir, int depth) {
  DIR *d = opendir(dir);
  if (!d) return errno == ENOENT ? 0 : -1;
  int removed = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    char path[4096];
    if (join(path, sizeof path, dir, e->d_name) < 0) continue;
    struct stat st;
    if (lstat(path, &st) < 0) continue;
    if (S_ISDIR(st.st_mode) && depth < 16) {
      int r = remove_tmp_under(path, depth + 1);
      if (r > 0) removed += r;
    } else if (S_ISREG(st.st_mode) && strstr(e->d_name, ".tmp.") && unlink(path) == 0) {
      removed++;
    }
  }
  closedir(d);
  return removed;
}

int result_remove_stale_tmp(const char *dir) { return remove_tmp_under(dir, 0); }
