/*
** api_packings: the /v1/packings handlers.  An upload arrives as a file
** (http.c streamed it there); it is read with the DEM core's readers, stored
** and answered 201, or refused with nothing stored.
*/
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "api_files.h"
#include "disk_health.h"
#include "http_errors.h"
#include "log.h"
#include "packings.h"
#include "purge.h"
#include "quota.h"
#include "store.h"

void api_packings_create(const api_request *rq, api_response *rs) {
  packing_format fmt = packings_content_format(rq->content_type);
  if (fmt == PACKING_FORMAT_NONE) {
    api_error(rs, 415, "unsupported_media_type", NULL,
              "Content-Type must be application/x-lammps-data (or text/plain) for a "
              "LAMMPS data file, or application/x-hdf5 for an HDF5 packing; got \"%.100s\"",
              rq->content_type ? rq->content_type : "(none)");
    return;
  }
  if (rq->body_too_large) {
    api_error(rs, 413, "payload_too_large", NULL,
              "packing upload exceeds %zu bytes (max_upload_bytes)",
              api_cfg()->max_upload_bytes);
    return;
  }
  if (api_stopping()) {
    api_error(rs, 503, "unavailable", NULL, "creepd is shutting down; upload again later");
    return;
  }
  if (disk_health_refuse(rs, "upload") < 0) return;
  if (!rq->upload_path) {
    api_error(rs, 500, "io_error", NULL, "the upload could not be written to disk");
    return;
  }
  /* Checked before the ingest (not in its transaction, unlike a job's
  ** quotas): concurrent uploads of one user may overrun it by one file. */
  if (quota_check_upload(rq->caller, rq->upload_len, rs) < 0) return;
  store_packing p;
  cr_error err;
  cr_error_clear(&err);
  if (packings_ingest(rq->upload_path, fmt, rq->caller->id, &p, &err) < 0) {
    if (err.code == CR_EINVAL) {
      api_error_from_cr(rs, &err);
    } else {
      log_error(0, "packings: upload of %llu bytes: %s", (unsigned long long)rq->upload_len,
                err.message);
      api_error(rs, 500, "io_error", NULL, "the packing could not be stored");
    }
    return;
  }
  char idtext[PACKING_ID_MAX];
  store_packing_id_text(p.id, idtext);
  log_info(0, "packing %s stored: %lld grains (%lld mobile), %s, %llu bytes received", idtext,
           p.grains, p.mobile_grains, p.format, (unsigned long long)rq->upload_len);
  rs->json = packing_to_json(&p);
  if (!rs->json) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  snprintf(rs->location, sizeof rs->location, "/v1/packings/%s", idtext);
  rs->status = 201;
}

/* Reads packing id, if the caller may; answers 404/500 otherwise. */
static int find_packing(const api_request *rq, int64_t id, store_packing *p,
                        api_response *rs) {
  int found = store_packing_get(id, p);
  if (found == 1 && !auth_can_read(rq->caller, p->owner_id, 0)) found = 0;
  char idtext[PACKING_ID_MAX];
  store_packing_id_text(id, idtext);
  if (found < 0) api_error(rs, 500, "internal_error", NULL, "cannot read packing %s", idtext);
  else if (found == 0) api_error(rs, 404, "not_found", NULL, "no packing %s", idtext);
  return found == 1 ? 0 : -1;
}

void api_packing_get(const api_request *rq, int64_t id, api_response *rs) {
  store_packing p;
  if (find_packing(rq, id, &p, rs) < 0) return;
  rs->json = packing_to_json(&p);
  rs->status = rs->json ? 200 : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

void api_packing_h5(const api_request *rq, int64_t id, api_response *rs) {
  store_packing p;
  if (find_packing(rq, id, &p, rs) < 0) return;
  char path[1400], idtext[PACKING_ID_MAX], name[PACKING_ID_MAX + 4], what[PACKING_ID_MAX + 16];
  packings_abs_path(&p, path, sizeof path);
  store_packing_id_text(id, idtext);
  snprintf(name, sizeof name, "%s.h5", idtext);
  snprintf(what, sizeof what, "packing %s", idtext);
  api_file_answer(rq, path, "application/x-hdf5", name, p.sha256, what, rs);
}

void api_packing_delete(const api_request *rq, int64_t id, api_response *rs) {
  store_packing p;
  if (find_packing(rq, id, &p, rs) < 0) return;
  char idtext[PACKING_ID_MAX];
  store_packing_id_text(id, idtext);
  if (!auth_can_change(rq->caller, p.owner_id)) {
    api_error(rs, 403, "forbidden", NULL, "packing %s is not yours to delete", idtext);
    return;
  }
  if (strcmp(p.source, "upload") != 0) {
    api_error(rs, 409, "conflict", NULL,
              "packing %s was prepared by job %lld and goes with it: purge the job "
              "(DELETE /v1/jobs/%lld?purge=true)", idtext, (long long)p.job_id,
              (long long)p.job_id);
    return;
  }
  int found = purge_packing(api_cfg()->data_dir, id);
  if (found <= 0) {
    if (found == 0) api_error(rs, 404, "not_found", NULL, "no packing %s", idtext);
    else api_error(rs, 500, "internal_error", NULL, "cannot delete packing %s", idtext);
    return;
  }
  log_info(0, "packing %s deleted by %s", idtext, rq->caller->name);
  rs->json = json_pack("{s:s, s:b}", "id", idtext, "purged", 1);
  rs->status = rs->json ? 200 : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
}
