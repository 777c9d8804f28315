/*
** result_stamp: provenance attributes on a result file's root (see
** result_stamp.h).
*/
#include "result_stamp.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "canon.h"
#include "h5util.h"

#ifndef CREEPD_VERSION
#define CREEPD_VERSION "unknown"
#endif

/* An attribute a kind may have written already (landscape and flux_fit
** write creepd_version themselves) is replaced, not duplicated. */
static int replace_string(hid_t f, const char *name, const char *value) {
  if (H5Aexists(f, name) > 0 && H5Adelete(f, name) < 0) return -1;
  return cr_h5_attr_string(f, name, value);
}

static int replace_int(hid_t f, const char *name, long long value) {
  if (H5Aexists(f, name) > 0 && H5Adelete(f, name) < 0) return -1;
  return cr_h5_attr_int(f, name, value);
}

static int utc_now(char out[32]) {
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm)) return -1;
  return strftime(out, 32, "%Y-%m-%dT%H:%M:%SZ", &tm) ? 0 : -1;
}

static int stamp(hid_t f, const char *kind, const json_t *params, int64_t job_id) {
  char hash[65], created[32];
  if (canon_spec_hash(kind, params, hash) < 0 || utc_now(created) < 0) return -1;
  json_t *spec = json_pack("{s:s, s:O}", "kind", kind, "params", params);
  size_t len;
  char *text = spec ? canon_dump(spec, 0, &len) : NULL;
  json_decref(spec);
  if (!text) return -1;
  int rc = replace_string(f, "creepd_version", CREEPD_VERSION) |
           replace_int(f, "job_id", (long long)job_id) |
           replace_string(f, "spec_hash", hash) | replace_string(f, "spec", text) |
           replace_string(f, "created_utc", created);
  free(text);
  return rc ? -1 : 0;
}

int result_stamp_h5(const char *path, const char *kind, const json_t *params,
                    int64_t job_id, cr_error *err) {
  cr_h5_lock();
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  int rc = f < 0 ? -1 : stamp(f, kind, params, job_id);
  if (f >= 0 && H5Fclose(f) < 0) rc = -1;
  cr_h5_unlock();
  if (rc < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot write the provenance attributes of %s",
                        path);
  return CR_OK;
}
