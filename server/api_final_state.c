/*
** api_final_state: GET /v1/jobs/{id}/final.data and /final.dump
** ?theta_deg=T[&perturbation_m=A], a dem_sweep angle's grains at the end of
** its run (the result file's <angle>/final_state group) as a LAMMPS data
** file (atom_style sphere, read_data) or a one-frame LAMMPS text dump
** (OVITO, read_dump), written by the engine's own writers (engine/lammps)
** into a temporary file of the job's result directory and served like the
** stored files (api_files.h: HEAD, one Range, X-Content-SHA256: the writers
** are deterministic, so a resumed download gets the same bytes).
*/
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "api.h"
#include "api_files.h"
#include "dem.h"
#include "h5util.h"
#include "http_errors.h"
#include "job_runner.h"
#include "log.h"
#include "sha256.h"

/* theta_deg (required) and perturbation_m (default 0): 0, or -1 answered. */
static int angle_args(const api_request *rq, double *theta, double *amp, api_response *rs) {
  int have_theta = 0;
  *amp = 0;
  for (size_t i = 0; i < rq->nargs; i++) {
    const char *k = rq->args[i].key, *v = rq->args[i].value ? rq->args[i].value : "";
    double *dst = strcmp(k, "theta_deg") == 0 ? theta : strcmp(k, "perturbation_m") == 0 ? amp : NULL;
    if (!dst) {
      api_error(rs, 422, "validation_failed", k,
                "%.64s: unknown query parameter; known: theta_deg, perturbation_m", k);
      return -1;
    }
    char *end;
    errno = 0;
    *dst = strtod(v, &end);
    if (!v[0] || *end || errno || !isfinite(*dst)) {
      api_error(rs, 422, "validation_failed", k, "%s: must be a number, got \"%.32s\"", k, v);
      return -1;
    }
    have_theta |= dst == theta;
  }
  if (!have_theta) {
    api_error(rs, 422, "validation_failed", "theta_deg",
              "theta_deg: required, the inclination of one of the sweep's angles");
    return -1;
  }
  return 0;
}

/* The angle's final state from the result file: 0, or -1 answered. */
static int read_final_state(const char *h5, double theta, double amp, dem_state *s,
                            dem_walls_kind *walls, long long *steps, api_response *rs) {
  char tname[64], angle[128], group[160];
  snprintf(tname, sizeof tname, "theta_deg=%.10g", theta); /* sweep_result.c's names */
  snprintf(angle, sizeof angle, "%s/perturbation_m=%.10g", tname, amp);
  snprintf(group, sizeof group, "%s/final_state", angle);
  cr_error err;
  cr_error_clear(&err);
  cr_h5_lock();
  hid_t f = cr_h5_open_read(h5);
  /* one component at a time: a missing parent is an error, not "no" */
  int has_angle = f >= 0 && H5Lexists(f, tname, H5P_DEFAULT) > 0 &&
                  H5Lexists(f, angle, H5P_DEFAULT) > 0;
  int has_state = has_angle && H5Lexists(f, group, H5P_DEFAULT) > 0;
  hid_t a = has_angle ? H5Gopen2(f, angle, H5P_DEFAULT) : -1;
  if (a < 0 || cr_h5_read_attr_int(a, "steps", steps) < 0) *steps = 0;
  if (a >= 0) H5Gclose(a);
  hid_t g = has_state ? H5Gopen2(f, group, H5P_DEFAULT) : -1;
  int rc = g >= 0 ? dem_packing_read_h5_loc(g, s, &err) : -1;
  /* a result from before the attribute: its sweeps had no side walls */
  if (rc == 0 && dem_packing_read_walls_loc(g, walls) < 0) {
    dem_state_free(s);
    rc = -1;
  }
  if (g >= 0) H5Gclose(g);
  if (f >= 0) H5Fclose(f);
  cr_h5_unlock();
  if (f < 0 || (has_state && rc != 0)) {
    api_error(rs, 500, "io_error", NULL, "the result file cannot be read");
    return -1;
  }
  if (!has_angle) {
    api_error(rs, 404, "not_found", "theta_deg",
              "the sweep has no angle theta_deg=%g, perturbation_m=%g", theta, amp);
    return -1;
  }
  if (!has_state) {
    api_error(rs, 409, "conflict", "theta_deg",
              "angle theta_deg=%g, perturbation_m=%g has no final state: it failed, or its "
              "job predates final states (a job run again keeps one)", theta, amp);
    return -1;
  }
  return 0;
}

/* Writes the export to a fresh temporary name in dir; 0 with path set. */
static int write_export(const char *dir, int dump, const dem_state *s, dem_walls_kind walls,
                        long long steps, const char *title, char *path, size_t n) {
  snprintf(path, n, "%s/export.tmp.XXXXXX", dir);
  int fd = mkstemp(path);
  if (fd < 0) return -1;
  close(fd);
  cr_error err;
  cr_error_clear(&err);
  int rc = dump ? dem_lammps_dump_append_walls(path, s, steps, 0, walls, &err)
                : dem_lammps_data_write(path, s, title, &err);
  if (rc != 0) {
    log_error(0, "export %s: %s", path, err.message);
    unlink(path);
  }
  return rc ? -1 : 0;
}

static void final_state(const api_request *rq, int64_t id, int dump, api_response *rs) {
  double theta, amp;
  if (angle_args(rq, &theta, &amp, rs) < 0) return;
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return;
  char dir[2048], h5[2100], kind[64];
  snprintf(dir, sizeof dir, "%s/%s", api_cfg()->data_dir, row.result_dir);
  snprintf(h5, sizeof h5, "%s/%s", dir, RESULT_H5_NAME);
  snprintf(kind, sizeof kind, "%s", row.kind);
  job_row_free(&row);
  if (strcmp(kind, "dem_sweep") != 0) {
    api_error(rs, 409, "conflict", NULL,
              "a %s job has no DEM final states: only dem_sweep jobs have them", kind);
    return;
  }
  dem_state s;
  memset(&s, 0, sizeof s);
  long long steps;
  dem_walls_kind walls = DEM_WALLS_NONE;
  if (read_final_state(h5, theta, amp, &s, &walls, &steps, rs) < 0) return;
  char title[160], path[2200], sha[65], name[128];
  snprintf(title, sizeof title, "creepd job %lld, theta_deg=%g, perturbation_m=%g: the "
           "grains at step %lld", (long long)id, theta, amp, steps);
  int rc = write_export(dir, dump, &s, walls, steps, title, path, sizeof path);
  dem_state_free(&s);
  if (rc < 0 || sha256_file_hex(path, sha) < 0) {
    if (rc == 0) unlink(path);
    api_error(rs, 500, "io_error", NULL, "the export of job %lld cannot be written",
              (long long)id);
    return;
  }
  snprintf(name, sizeof name, "job-%lld-theta%g-A%g.%s", (long long)id, theta, amp,
           dump ? "dump" : "data");
  api_file_answer(rq, path, "text/plain; charset=utf-8", name, sha, "the export", rs);
  unlink(path); /* served from the open descriptor */
}

void api_job_final_data(const api_request *rq, int64_t id, api_response *rs) {
  final_state(rq, id, 0, rs);
}

void api_job_final_dump(const api_request *rq, int64_t id, api_response *rs) {
  final_state(rq, id, 1, rs);
}
