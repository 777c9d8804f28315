/*
** dem_frame: the analysis view (frame.h) of the engine's live state.  The
** arrays are shared, not copied: the view is valid until the next step.
*/
#ifndef CR_DEM_FRAME_ADAPTER_H
#define CR_DEM_FRAME_ADAPTER_H

#include "dem.h"
#include "frame.h"

static inline cr_dem_frame cr_dem_frame_of_state(const dem_state *s, double t_s,
                                                 int with_virial) {
  cr_dem_frame f = {
      .n = s->n, .t_s = t_s, .L_x_m = s->hi[0] - s->lo[0],
      .L_y_m = s->hi[1] - s->lo[1], .id = s->id, .type = s->type,
      .radius = s->radius, .mass = s->mass, .x = s->x, .y = s->y, .z = s->z,
      .ix = s->ix, .iy = s->iy, .vx = s->vx, .vy = s->vy, .vz = s->vz,
      .virial = with_virial ? s->virial : NULL};
  return f;
}

#endif
