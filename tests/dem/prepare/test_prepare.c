/*
** test_prepare: packing preparation.  Insertion: no two grains overlap
** (all pairs, periodic images), all inside the column, the target packing
** fraction is reached, masses follow the density, the same seed repeats and
** another seed differs.  A full small preparation: it settles (kinetic energy
** below the threshold), the layer is lower than the insertion column, exactly
** the grains below 1.2 d_mean are frozen, all velocities are zero.
** Checkpoints: a preparation cancelled midway and called again continues
** from its checkpoint to a packing bitwise equal to an uninterrupted one; a
** checkpoint left by another preparation (other seed) is not continued.
** Side walls: insertion keeps every centre in [R, L_y - R] with no overlap
** (y not wrapped) and grains reach both walls; rough walls without the
** planes are refused.  Cancel: the insertion stops at its next poll.
*/
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "prepare.h"

/* The default spec with n grains in a 12 x 6 d_mean box. */
static void box_spec(cr_dem_prepare_spec *s, size_t n) {
  cr_dem_prepare_spec_default(s);
  s->grains = n;
  s->L_x_m = 12 * 0.0034;
  s->L_y_m = 6 * 0.0034;
}

static void insertion(void) {
  cr_dem_prepare_spec s;
  box_spec(&s, 800);
  dem_state a, b, c;
  cr_dem_prepare_report ra, rb, rc;
  cr_error err = {0};
  CHECK(cr_dem_prepare_insert(&s, NULL, &a, &ra, &err) == 0);
  CHECK(cr_dem_prepare_insert(&s, NULL, &b, &rb, &err) == 0);
  s.seed = 2;
  CHECK(cr_dem_prepare_insert(&s, NULL, &c, &rc, &err) == 0);
  if (err.code) { fprintf(stderr, "%s\n", err.message); check_failures++; return; }
  double vol = 0, H = ra.insert_height_m;
  int overlaps = 0, outside = 0, mass_ok = 1;
  for (size_t i = 0; i < a.n; i++) {
    double r = a.radius[i];
    vol += 4.0 / 3.0 * M_PI * r * r * r;
    mass_ok &= fabs(a.mass[i] - 2500 * 4.0 / 3.0 * M_PI * r * r * r) <= 1e-12 * a.mass[i];
    outside += a.x[i] < 0 || a.x[i] >= s.L_x_m || a.y[i] < 0 || a.y[i] >= s.L_y_m ||
               a.z[i] - r < -1e-15 || a.z[i] + r > H + 1e-12 ||
               2 * r < s.d_min_m || 2 * r > s.d_max_m;
    for (size_t j = 0; j < i; j++) {
      double dx = a.x[i] - a.x[j], dy = a.y[i] - a.y[j], dz = a.z[i] - a.z[j];
      dx -= s.L_x_m * round(dx / s.L_x_m);
      dy -= s.L_y_m * round(dy / s.L_y_m);
      double rr = r + a.radius[j];
      overlaps += dx * dx + dy * dy + dz * dz < rr * rr;
    }
  }
  CHECK(overlaps == 0);
  CHECK(outside == 0);
  CHECK(mass_ok);
  CHECK_NEAR(ra.insert_packing_fraction, vol / (H * s.L_x_m * s.L_y_m), 0, 1e-12);
  printf("inserted %zu grains at packing fraction %.4f (target 0.4)\n", a.n,
         ra.insert_packing_fraction);
  CHECK(ra.insert_packing_fraction > 0.3 && ra.insert_packing_fraction <= 0.4 + 1e-12);
  CHECK(memcmp(a.x, b.x, sizeof(double) * a.n) == 0 &&
        memcmp(a.z, b.z, sizeof(double) * a.n) == 0);
  CHECK(memcmp(a.x, c.x, sizeof(double) * a.n) != 0);
  dem_state_free(&a);
  dem_state_free(&b);
  dem_state_free(&c);
  /* grains for a layer depth: N V_mean = depth d_mean A phi */
  size_t n = cr_dem_prepare_grains_for_depth(15, 0.0026, 0.0042, 0.1, 0.02, 0.6);
  double v = M_PI / 6 * (pow(0.0042, 4) - pow(0.0026, 4)) / (4 * 0.0016);
  CHECK(n == (size_t)ceil(15 * 0.0034 * 0.1 * 0.02 * 0.6 / v));
  s.L_y_m = 0.005; /* narrower than 2 d_max */
  CHECK(cr_dem_prepare_insert(&s, NULL, &a, &ra, &err) != 0 && err.code == CR_EINVAL);
}

static void walled_insertion(void) {
  cr_dem_prepare_spec s;
  cr_dem_prepare_spec_default(&s);
  s.grains = 600;
  s.L_x_m = 10 * 0.0034;
  s.L_y_m = 5 * 0.0034;
  s.sim.side_walls.type = DEM_SIDE_WALLS_FLAT;
  dem_state a;
  cr_dem_prepare_report ra;
  cr_error err = {0};
  if (cr_dem_prepare_insert(&s, NULL, &a, &ra, &err) != 0) {
    CHECK_MSG(0, "%s", err.message);
    return;
  }
  int overlaps = 0, outside = 0, near_lo = 0, near_hi = 0;
  for (size_t i = 0; i < a.n; i++) {
    double r = a.radius[i];
    outside += a.y[i] < r || a.y[i] > s.L_y_m - r;
    near_lo += a.y[i] < 1.2 * r;
    near_hi += a.y[i] > s.L_y_m - 1.2 * r;
    for (size_t j = 0; j < i; j++) {
      double dx = a.x[i] - a.x[j], dy = a.y[i] - a.y[j], dz = a.z[i] - a.z[j];
      dx -= s.L_x_m * round(dx / s.L_x_m);
      double rr = r + a.radius[j];
      overlaps += dx * dx + dy * dy + dz * dz < rr * rr;
    }
  }
  CHECK(overlaps == 0);
  CHECK_MSG(outside == 0, "%d grains inside a wall", outside);
  CHECK_MSG(near_lo > 0 && near_hi > 0, "no grain near a wall (%d, %d)", near_lo, near_hi);
  dem_state_free(&a);
  s.sim.side_walls.type = DEM_SIDE_WALLS_NONE;
  s.rough_wall_d = 1;
  CHECK(cr_dem_prepare_insert(&s, NULL, &a, &ra, &err) != 0 &&
        strcmp(err.field, "rough_wall_d") == 0);
}

static void settle_small(void) {
  cr_dem_prepare_spec s;
  cr_dem_prepare_spec_default(&s);
  s.grains = 80;
  s.L_x_m = 8 * 0.0034;
  s.L_y_m = 4 * 0.0034;
  s.sim.contact.E_Pa = 5e5;
  s.settle_s = 1.0;
  dem_state st;
  cr_dem_prepare_report r;
  cr_error err = {0};
  CHECK(cr_dem_prepare(&s, NULL, &st, &r, &err) == 0);
  if (err.code) { fprintf(stderr, "%s\n", err.message); check_failures++; return; }
  printf("settled in %lld steps (%.3f s): KE/grain %.3g J (threshold %.3g J), "
         "top %.4f m (column %.4f m), %zu frozen\n", r.steps, r.settle_time_s,
         r.ke_per_grain_J, r.ke_threshold_J, r.layer_top_m, r.insert_height_m,
         r.frozen);
  CHECK(r.reached_ke && r.ke_per_grain_J < r.ke_threshold_J);
  double m_mean = 2500 * M_PI / 6 * pow(r.d_mean_m, 3);
  CHECK_NEAR(r.ke_threshold_J, 1e-5 * m_mean * 9.81 * r.d_mean_m, 0, 1e-12);
  CHECK(r.layer_top_m < r.insert_height_m);
  size_t frozen = 0, wrong = 0;
  for (size_t i = 0; i < st.n; i++) {
    int below = st.z[i] < 1.2 * r.d_mean_m;
    frozen += below;
    wrong += below != (st.type[i] == DEM_TYPE_FROZEN);
    wrong += st.vx[i] != 0 || st.vy[i] != 0 || st.vz[i] != 0 || st.wx[i] != 0 ||
             st.wy[i] != 0 || st.wz[i] != 0 || !(st.z[i] > 0);
  }
  CHECK(wrong == 0 && frozen == r.frozen && frozen > 0 && frozen < st.n);
  dem_state_free(&st);
}

static void small_spec(cr_dem_prepare_spec *s, uint64_t seed) {
  cr_dem_prepare_spec_default(s);
  s->grains = 80;
  s->L_x_m = 8 * 0.0034;
  s->L_y_m = 4 * 0.0034;
  s->sim.contact.E_Pa = 5e5;
  s->settle_s = 1.0;
  s->check_every = 500;
  s->seed = seed;
}

static int same_state(const dem_state *a, const dem_state *b) {
  if (a->n != b->n) return 0;
  size_t bytes = sizeof(double) * a->n;
  return !memcmp(a->x, b->x, bytes) && !memcmp(a->y, b->y, bytes) &&
         !memcmp(a->z, b->z, bytes) && !memcmp(a->radius, b->radius, bytes) &&
         !memcmp(a->type, b->type, sizeof(int) * a->n) &&
         !memcmp(a->id, b->id, sizeof(a->id[0]) * a->n);
}

typedef struct cancel_after {
  atomic_int flag;
  int calls, after;
} cancel_after;

/* Counts the settling loop's reports (one per chunk of check_every steps;
** the engine's own "dem steps" reports are not counted). */
static void count_progress(void *user, double fraction, const char *msg) {
  (void)fraction;
  cancel_after *c = user;
  if (strncmp(msg, "prepare", 7) != 0) return;
  if (++c->calls == c->after) atomic_store(&c->flag, 1);
}

static void checkpoint_resume(void) {
  cr_dem_prepare_spec s;
  small_spec(&s, 3);
  dem_state ref, got, other_ref, other;
  cr_dem_prepare_report rr, rg, ro;
  cr_error err = {0};
  CHECK(cr_dem_prepare(&s, NULL, &ref, &rr, &err) == 0);
  char dir[] = "/tmp/test_prepare_ckpt.XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, CR_DEM_PREPARE_CHECKPOINT);
  /* cancelled after 3 chunks (checkpoints after each: interval 0) */
  cancel_after c = {.after = 3};
  cr_run_ctx ctx = {.progress = count_progress, .progress_user = &c,
                    .cancel = &c.flag, .checkpoint_dir = dir,
                    .checkpoint_interval_s = 0};
  CHECK(cr_dem_prepare(&s, &ctx, &got, &rg, &err) == CR_ECANCELLED);
  CHECK(access(path, F_OK) == 0);
  cr_error_clear(&err);
  /* continued, not restarted: only the chunks after the third are run */
  cancel_after chunks = {.after = -1};
  cr_run_ctx resume = {.progress = count_progress, .progress_user = &chunks,
                       .checkpoint_dir = dir, .checkpoint_interval_s = 1e9};
  CHECK(cr_dem_prepare(&s, &resume, &got, &rg, &err) == 0);
  CHECK(chunks.calls == (int)(rr.steps / s.check_every) - 3);
  CHECK(same_state(&ref, &got));
  CHECK(rg.steps == rr.steps && rg.settle_time_s == rr.settle_time_s &&
        rg.reached_ke == rr.reached_ke && rg.frozen == rr.frozen);
  printf("resumed preparation: %lld steps, %d chunks after the resume, bitwise equal: %d\n", rg.steps, chunks.calls,
         same_state(&ref, &got));
  /* the file now belongs to seed 3: a seed-4 preparation starts afresh */
  small_spec(&s, 4);
  CHECK(access(path, F_OK) == 0);
  CHECK(cr_dem_prepare(&s, NULL, &other_ref, &ro, &err) == 0);
  CHECK(cr_dem_prepare(&s, &resume, &other, &ro, &err) == 0);
  CHECK(same_state(&other_ref, &other) && !same_state(&ref, &other));
  unlink(path);
  rmdir(dir);
  dem_state_free(&ref);
  dem_state_free(&got);
  dem_state_free(&other_ref);
  dem_state_free(&other);
}

/* The insertion polls the cancel flag between tries: a cancelled run stops
** within a few thousand tries (however many a crowded column would need),
** and the same spec runs to the end once the flag is clear. */
static void cancelled_insertion(void) {
  cr_dem_prepare_spec s;
  box_spec(&s, 200000);
  atomic_int cancel = 1;
  cr_run_ctx ctx = {.cancel = &cancel};
  dem_state a;
  cr_dem_prepare_report ra;
  cr_error err = {0};
  CHECK(cr_dem_prepare_insert(&s, &ctx, &a, &ra, &err) != 0 && err.code == CR_ECANCELLED);
  CHECK_MSG(strstr(err.message, "cancelled while inserting grain") != NULL, "%s", err.message);
  /* at the first poll: the first try of every grain counts, so at most
  ** TRIES_PER_POLL (4096) grains were placed */
  size_t at = 0;
  CHECK(sscanf(err.message, "cancelled while inserting grain %zu", &at) == 1 && at >= 1 &&
        at <= 4097);
  cancel = 0;
  s.grains = 800;
  cr_error_clear(&err);
  CHECK(cr_dem_prepare_insert(&s, &ctx, &a, &ra, &err) == 0 && a.n == 800);
  dem_state_free(&a);
}

int main(void) {
  insertion();
  cancelled_insertion();
  walled_insertion();
  settle_small();
  checkpoint_resume();
  return check_report("test_prepare");
}
