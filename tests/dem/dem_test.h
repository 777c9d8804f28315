/*
** dem_test.h: shared fixtures of the DEM engine tests (tests/dem).  The
** assertions are tests/common/check.h's, included here for every test.
*/
#ifndef CR_DEM_TEST_H
#define CR_DEM_TEST_H

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem.h"

/* Head-on collision of two equal spheres (diameter d, density 2500) at
** relative speed v_rel in free space, starting gap_m apart; returns the
** measured restitution -v_rel,after / v_rel,before, or NAN on an engine
** error. */
double dem_test_collide(const dem_params *p, double d_m, double v_rel,
                        double gap_m, long *steps_out);

/* A random, non-overlapping polydisperse packing of n grains (diameters
** 2.6..4.2 mm, density 2500) in a box lx x ly, heights 0..lz, from seed. */
int dem_test_random_gas(dem_state *s, size_t n, double lx, double ly,
                        double lz, unsigned seed, cr_error *err);

#endif
