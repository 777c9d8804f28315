# cr_dem_analysis: DEM measurements and transition/sweep analysis as pure
# functions on arrays (depth bins, averaging windows, profiles with jackknife
# errors, the kink finder, the collapse fits).  No dependence on the engine:
# the native engine and LAMMPS dumps feed it the same frames.
add_library(cr_dem_analysis STATIC
  depth_bins.c lsq.c window.c window_io.c since_tilt.c profiles.c transition.c
  sweep_analysis.c)
target_include_directories(cr_dem_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_dem_analysis PUBLIC cr_common cr_io m)
