/*
** contact.h: the contact-law interface of the DEM engine.
**
** One physical model per file (hertz_mindlin.c so far), reached through a
** table of function pointers, the way LAMMPS has one pair style per file.
** A law turns dem_contact_params into its coefficients once (setup), then
** gives the force of one grain-grain contact (pair), of one grain-wall
** contact (wall: the floor and the side walls) and, for speed, the whole loop over a range of the
** neighbour list (pair_loop), so that its kernel is inlined there.
**
** History is per contact, history_size doubles (tangential displacement for
** Mindlin); it is stored in i's frame (j's view is its negative).
**
** A law also owns its parameters: their defaults, the reader of the JSON
** object params.contact, the checker and the canonical JSON.  The dem kind,
** the dem_sweep kind and the engine's dem_params_check all reach them
** through dem_contact_read / dem_contact_check below, so the validator's
** rules and the engine's are the same code.
*/
#ifndef CR_DEM_CONTACT_H
#define CR_DEM_CONTACT_H

#include <jansson.h>
#include <stddef.h>

#include "cr_error.h"
#include "dem.h"

#define DEM_HISTORY_MAX 3
#define DEM_COEFFS_MAX 16 /* doubles of law coefficients */

/* One contact as seen from grain i (the force returned acts on i). */
typedef struct dem_pair_in {
  double delx, dely, delz; /* x_i - x_j (centre to centre), m */
  double rsq;              /* |del|^2 */
  double radi, radj, mi, mj;
  int frozen_i, frozen_j;  /* effective mass of a frozen-grain contact is
                           ** the other grain's mass (LAMMPS fix freeze) */
  double vi[3], vj[3], wi[3], wj[3];
} dem_pair_in;

typedef struct dem_pair_out {
  double f[3];     /* force on i (j gets -f) */
  double ti[3];    /* torque on i */
  double tj[3];    /* torque on j */
  double delta;    /* overlap, m */
} dem_pair_out;

/* Neighbour list and grain data as the pair loop reads them. */
typedef struct dem_force_view {
  const double *pos4;          /* x y z R per grain, packed */
  const double *kin;           /* vx vy vz wx wy wz m frozen per grain; the
                               ** frozen slot is a 64-bit mask, all ones for
                               ** a frozen grain (dem_sim_refresh_packed) */
  /* The entries to look at (screen.c), in row order: entry cand_p[k] of
  ** the list pairs row cand_i[k] with jn[cand_p[k]]. */
  const int *cand_p, *cand_i;
  size_t cand_n;
  const int *jn;               /* partner slot, per entry */
  const unsigned char *shift;  /* periodic image code of j, 0..8 */
  const double *shift_x, *shift_y; /* image code -> offset added to x_j, m */
  double *hist;                /* history, history_size per pair */
  unsigned char *touch;        /* 1 while in contact */
  int history_update;          /* 0 during a setup evaluation */
} dem_force_view;

/* Where a thread accumulates: fx fy fz tx ty tz per grain, interleaved. */
typedef struct dem_force_accum {
  double *f6;
  double *virial;              /* 6 per grain, or NULL: not this step */
  size_t contacts;             /* touching pairs seen */
} dem_force_accum;

typedef struct dem_contact_law {
  const char *name;
  int history_size;
  /* Fills coeffs (DEM_COEFFS_MAX doubles) from params and the time step. */
  int (*setup)(double *coeffs, const dem_contact_params *p, double dt_s,
               cr_error *err);
  /* Contact force; h is the pair history (advanced if history_update). Only
  ** called for touching pairs (rsq < (radi+radj)^2). */
  void (*pair)(const double *coeffs, const dem_pair_in *in, double *h,
               int history_update, dem_pair_out *out);
  /* Contact of grain i with a plane wall (the floor, a side wall): del is
  ** the grain's centre minus its foot on the plane, one non-zero component
  ** (|del| <= radius); adds force and torque into f[3], t[3].  A wall whose
  ** friction differs from the grains' gets coefficients of its own (setup
  ** with that friction). */
  void (*wall)(const double *coeffs, const double del[3], double radius,
               double mass, const double v[3], const double w[3], double *h,
               int history_update, double f[3], double t[3]);
  /* Elastic energy stored in a contact of overlap delta (for checks). */
  double (*pair_energy)(const double *coeffs, double delta, double radi,
                        double radj);
  double (*wall_energy)(const double *coeffs, double delta, double radius);
  /* The touching ones among the view's candidates into acc (f_i += f,
  ** f_j -= f), in candidate order; resets the history of candidates that
  ** stopped touching. */
  void (*pair_loop)(const double *coeffs, const dem_force_view *v,
                    dem_force_accum *acc);
  /* The law's defaults (model included). */
  void (*default_params)(dem_contact_params *out);
  /* The object params.contact at path (an object naming this law or no
  ** model): absent keys take the defaults, unknown keys are refused, then
  ** check_params. */
  int (*read_params)(const json_t *contact, const char *path,
                     dem_contact_params *out, cr_error *err);
  /* The law's rules; errors name path.KEY ("params.contact.restitution"). */
  int (*check_params)(const dem_contact_params *p, const char *path,
                      cr_error *err);
  /* The canonical, fully-defaulted object (new reference; NULL: no memory). */
  json_t *(*write_params)(const dem_contact_params *p);
} dem_contact_law;

/* The registered laws, by name ("hertz_mindlin"); NULL if unknown. */
const dem_contact_law *dem_contact_law_find(const char *name);
/* Law k of the registry (0 is the default law), NULL past the last. */
const dem_contact_law *dem_contact_law_at(size_t k);

/* The default law's defaults. */
void dem_contact_default(dem_contact_params *p);
/* Reads params.contact (contact may be NULL: all defaults): "model" picks
** the law from the registry, the law reads and checks the rest. */
int dem_contact_read(const json_t *contact, const char *path,
                     dem_contact_params *p, cr_error *err);
/* The rules of p's law (an unknown model is an error at path.model). */
int dem_contact_check(const dem_contact_params *p, const char *path,
                      cr_error *err);
/* Canonical JSON of p (new reference); NULL for an unknown model or no
** memory. */
json_t *dem_contact_to_json(const dem_contact_params *p);

extern const dem_contact_law dem_law_hertz_mindlin;

#endif
