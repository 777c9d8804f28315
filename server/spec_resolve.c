/*
** spec_resolve: job references in specs (see spec_resolve.h).
*/
#include "spec_resolve.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5util.h"
#include "job_runner.h"
#include "json_build.h"
#include "store.h"

#define FIELD "params.initial.job_id"

/* The final z_m of a succeeded landscape job, as a JSON array. */
static json_t *final_profile(long long job_id, const char *data_dir, cr_error *err) {
  job_row row;
  int found = store_get_job(job_id, 0, &row);
  if (found <= 0) {
    cr_error_set(err, found < 0 ? CR_EINTERNAL : CR_EINVAL, FIELD,
                 found < 0 ? "cannot read job %lld" : "no job %lld", job_id);
    return NULL;
  }
  if (strcmp(row.kind, "landscape") != 0 || row.state != JOB_SUCCEEDED || !row.result_dir) {
    cr_error_set(err, CR_EINVAL, FIELD,
                 "job %lld is a %s job in state %s; the initial profile must come "
                 "from a succeeded landscape job",
                 job_id, row.kind, job_state_name(row.state));
    job_row_free(&row);
    return NULL;
  }
  char path[2048];
  snprintf(path, sizeof path, "%s/%s/%s", data_dir, row.result_dir, RESULT_H5_NAME);
  job_row_free(&row);
  double *z = NULL;
  size_t n = 0;
  int rc = -1;
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  if (f >= 0) {
    rc = cr_h5_read_doubles(f, "/final/z_m", &z, &n);
    H5Fclose(f);
  }
  cr_h5_unlock();
  if (rc < 0) {
    cr_error_set(err, CR_EINTERNAL, FIELD, "cannot read the final profile of job %lld", job_id);
    return NULL;
  }
  json_t *arr = json_array();
  int ok = arr != NULL;
  for (size_t i = 0; ok && i < n; i++) cr_json_append(arr, json_real(z[i]), &ok);
  free(z);
  if (!ok) cr_error_set(err, CR_ENOMEM, FIELD, "out of memory reading the final profile of job %lld",
                        job_id);
  return cr_json_done(arr, ok);
}

json_t *spec_resolve_refs(const json_t *spec, const char *data_dir, cr_error *err) {
  const json_t *kind = json_object_get(spec, "kind");
  const json_t *initial = json_object_get(json_object_get(spec, "params"), "initial");
  const json_t *type = json_object_get(initial, "type");
  if (!json_is_string(kind) || strcmp(json_string_value(kind), "landscape") != 0 ||
      !json_is_string(type) || strcmp(json_string_value(type), "job") != 0)
    return json_incref((json_t *)spec);
  const json_t *id = json_object_get(initial, "job_id");
  if (!json_is_integer(id) || json_integer_value(id) < 1) {
    cr_error_set(err, CR_EINVAL, FIELD, "must be a positive integer job id");
    return NULL;
  }
  if (json_object_size(initial) != 2) {
    cr_error_set(err, CR_EINVAL, "params.initial",
                 "with \"type\": \"job\" only \"job_id\" may be given");
    return NULL;
  }
  json_t *z = final_profile(json_integer_value(id), data_dir, err);
  if (!z) return NULL;
  json_t *copy = json_deep_copy(spec);
  json_t *resolved = json_pack("{s:s, s:o}", "type", "profile", "z_m", z);
  if (!copy || !resolved) {
    json_decref(copy);
    json_decref(resolved);
    cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
    return NULL;
  }
  if (json_object_set_new(json_object_get(copy, "params"), "initial", resolved) != 0) {
    json_decref(copy);
    cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
    return NULL;
  }
  return copy;
}
