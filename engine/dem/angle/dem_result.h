/*
** dem_result: one angle's results written out: into an HDF5 group (profiles
** as datasets with "units" and "description" attributes, transition values
** as attributes whose names carry their units) and as the JSON summary.
** Used by the `dem` kind (one group "/", result.json) and by the sweep (a
** group per angle).  Undefined values are NaN in HDF5 and null in JSON.
*/
#ifndef CR_DEM_RESULT_H
#define CR_DEM_RESULT_H

#include <hdf5.h>
#include <jansson.h>

#include "dem_angle.h"

/* Writes groups "profile", "transition" and "normalized" under loc; the
** caller holds cr_h5_lock.  Returns 0 or -1. */
int cr_dem_result_write_h5(hid_t loc, const cr_dem_angle_spec *spec,
                           const cr_dem_angle_result *res);

/* The JSON summary (new reference, NULL on out-of-memory):
**   theta_deg, perturbation_m, z_c_m, z_c_err_m, u_x_c_m_s, u_x_c_err_m_s,
**   mu_c, mu_c_err, surface_u_x_m_s, surface_flow_thickness_m, flowing,
**   transition {...}, profile {z_m, <field>, <field>_err, ...},
**   normalized {mu_over_mu_c, u_over_u_c}, run {...}. */
json_t *cr_dem_result_to_json(const cr_dem_angle_spec *spec,
                              const cr_dem_angle_result *res);

/* A JSON number, or null when v is not finite. */
json_t *cr_dem_json_number(double v);

#endif
