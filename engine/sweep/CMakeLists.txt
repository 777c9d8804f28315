# engine/sweep: the dem_sweep job kind (one packing, many inclinations,
# checkpoints, the collapse) and its LAMMPS/MPI backend.  Library cr_sweep.
# It builds on the DEM core (cr_dem), its analysis (cr_dem_analysis) and the
# dem kind's spec readers, one-angle output and preparation (cr_dem_kind).
add_library(cr_sweep STATIC
  sweep_limits.c
  sweep_spec.c
  sweep_angle.c
  sweep_native.c
  sweep_packing.c
  sweep_progress.c
  sweep_collapse.c
  sweep_result.c
  sweep_run.c
  sweep_kind.c
  sweep_tables.c
  sweep_format.c
  lammps_deck.c
  lammps_log.c
  lammps_dump.c
  lammps_proc.c
  lammps_backend.c)
target_include_directories(cr_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_sweep PUBLIC cr_dem_kind cr_dem_prepare cr_dem_analysis
  cr_dem cr_common cr_io PkgConfig::JANSSON PkgConfig::HDF5 Threads::Threads m)

if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
