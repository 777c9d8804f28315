/*
** hertz_mindlin_impl.h: what hertz_mindlin.c (the law, one contact at a
** time) and hertz_mindlin_loop.c (the same law over the neighbour list,
** two contacts per SIMD step) share: the coefficient slots; and the
** parameter functions of hertz_mindlin_params.c that the law's table names.
*/
#ifndef CR_DEM_HERTZ_MINDLIN_IMPL_H
#define CR_DEM_HERTZ_MINDLIN_IMPL_H

#include "contact.h"

enum {
  C_KN,       /* 4/3 E* (pair), Pa */
  C_ALPHA,    /* damping constant of eta_n = alpha sqrt(m* knfac) */
  C_KT,       /* 8 G* (pair), Pa */
  C_XT,       /* eta_t / eta_n */
  C_MU,       /* sliding friction */
  C_DT,       /* time step, s */
  C_LIMIT,    /* 1: limit_damping */
  C_KN_WALL,  /* floor normal constant, Pa */
  C_KT_WALL   /* floor tangential constant, Pa */
};


#define FRAME_EPSILON 1e-10

void dem_hm_pair_loop(const double *c, const dem_force_view *v,
                      dem_force_accum *acc);

void dem_hm_default_params(dem_contact_params *p);
int dem_hm_read_params(const json_t *c, const char *path,
                       dem_contact_params *p, cr_error *err);
int dem_hm_check_params(const dem_contact_params *p, const char *path,
                        cr_error *err);
json_t *dem_hm_write_params(const dem_contact_params *p);

#endif
