/*
** spec_resolve: job references in specs (see spec_resolve.h).  What may be
** a reference, and what replaces it, each kind declares (cr_kind.job_ref);
** this file names no kind.
*/
#include "spec_resolve.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5util.h"
#include "job_runner.h"
#include "json_build.h"
#include "auth.h"
#include "kinds.h"
#include "store.h"

/* The array at ref->dataset of a succeeded job of kind k, as JSON; field
** names the job id in errors. */
static json_t *job_data(const cr_kind *k, long long job_id, const char *data_dir,
                        const char *field, cr_error *err) {
  const cr_kind_job_ref *ref = k->job_ref;
  job_row row;
  int found = store_get_job(job_id, 0, &row);
  /* A job the submitter cannot read is answered as if absent (auth.h). */
  const user_info *who = auth_current();
  if (found == 1 && who && !auth_can_read(who, row.owner_id, row.shared)) {
    job_row_free(&row);
    found = 0;
  }
  if (found <= 0) {
    cr_error_set(err, found < 0 ? CR_EINTERNAL : CR_EINVAL, field,
                 found < 0 ? "cannot read job %lld" : "no job %lld", job_id);
    return NULL;
  }
  if (strcmp(row.kind, k->name) != 0 || row.state != JOB_SUCCEEDED || !row.result_dir) {
    cr_error_set(err, CR_EINVAL, field,
                 "job %lld is a %s job in state %s; the %s %s must come "
                 "from a succeeded %s job",
                 job_id, row.kind, job_state_name(row.state), ref->member, ref->what, k->name);
    job_row_free(&row);
    return NULL;
  }
  char path[2048];
  snprintf(path, sizeof path, "%s/%s/%s", data_dir, row.result_dir, RESULT_H5_NAME);
  job_row_free(&row);
  double *v = NULL;
  size_t n = 0;
  int rc = -1;
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  if (f >= 0) {
    rc = cr_h5_read_doubles(f, ref->dataset, &v, &n);
    H5Fclose(f);
  }
  cr_h5_unlock();
  if (rc < 0) {
    cr_error_set(err, CR_EINTERNAL, field, "cannot read %s of job %lld", ref->dataset, job_id);
    return NULL;
  }
  json_t *arr = json_array();
  int ok = arr != NULL;
  for (size_t i = 0; ok && i < n; i++) cr_json_append(arr, json_real(v[i]), &ok);
  free(v);
  if (!ok) cr_error_set(err, CR_ENOMEM, field, "out of memory reading %s of job %lld",
                        ref->dataset, job_id);
  return cr_json_done(arr, ok);
}

json_t *spec_resolve_refs(const json_t *spec, const char *data_dir, cr_error *err) {
  const json_t *kind = json_object_get(spec, "kind");
  const cr_kind *k = json_is_string(kind) ? kinds_find(json_string_value(kind), NULL) : NULL;
  const cr_kind_job_ref *ref = k ? k->job_ref : NULL;
  const json_t *member = ref ? json_object_get(json_object_get(spec, "params"), ref->member) : NULL;
  const json_t *type = json_object_get(member, "type");
  if (!json_is_string(type) || strcmp(json_string_value(type), "job") != 0)
    return json_incref((json_t *)spec);
  char field[128], id_field[160];
  snprintf(field, sizeof field, "params.%s", ref->member);
  snprintf(id_field, sizeof id_field, "%s.job_id", field);
  const json_t *id = json_object_get(member, "job_id");
  if (!json_is_integer(id) || json_integer_value(id) < 1) {
    cr_error_set(err, CR_EINVAL, id_field, "must be a positive integer job id");
    return NULL;
  }
  if (json_object_size(member) != 2) {
    cr_error_set(err, CR_EINVAL, field, "with \"type\": \"job\" only \"job_id\" may be given");
    return NULL;
  }
  json_t *data = job_data(k, json_integer_value(id), data_dir, id_field, err);
  if (!data) return NULL;
  json_t *copy = json_deep_copy(spec);
  json_t *resolved = json_pack("{s:s, s:o}", "type", ref->resolved_type, ref->key, data);
  if (!copy || !resolved) {
    json_decref(copy);
    json_decref(resolved);
    cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
    return NULL;
  }
  if (json_object_set_new(json_object_get(copy, "params"), ref->member, resolved) != 0) {
    json_decref(copy);
    cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
    return NULL;
  }
  return copy;
}
