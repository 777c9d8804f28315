# engine/sweep: the dem_sweep job kind (one packing, many inclinations,
# checkpoints, the collapse) and its LAMMPS/MPI backend (lammps_backend, on
# engine/lammps).  Library cr_sweep.  It builds on the DEM core (cr_dem), its
# analysis (cr_dem_analysis), the angle library's spec readers, measurement
# and one-angle output (cr_dem_angle) and the preparation (cr_dem_prepare).
add_library(cr_sweep STATIC
  sweep_limits.c
  sweep_spec.c
  sweep_presets.c
  sweep_angle.c
  sweep_native.c
  sweep_packing.c
  sweep_progress.c
  sweep_collapse.c
  sweep_hysteresis.c
  sweep_result.c
  sweep_run.c
  sweep_kind.c
  sweep_tables.c
  sweep_format.c
  lammps_backend.c)
target_include_directories(cr_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_sweep PUBLIC cr_dem_angle cr_dem_prepare cr_lammps
  cr_dem_analysis cr_dem cr_common cr_io PkgConfig::JANSSON PkgConfig::HDF5 Threads::Threads m)

if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
