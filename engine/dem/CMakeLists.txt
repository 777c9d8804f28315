# cr_dem: the native DEM engine (dem.h): state, contact laws, neighbour
# list, LAMMPS-order integrator on a thread team, LAMMPS data/dump and HDF5
# packing/checkpoint I/O.  analysis/ and kind/ belong to the analysis side.
add_library(cr_dem STATIC
  state.c params.c contact.c hertz_mindlin.c hertz_mindlin_loop.c
  hertz_mindlin_params.c
  restitution.c rng.c
  thread_pool.c neighbor.c screen.c sim.c lammps_io.c packing_h5.c checkpoint.c)
target_include_directories(cr_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_dem PUBLIC cr_common cr_io Threads::Threads m)
# The hot loop is worth more than the default -O2 of RelWithDebInfo.
target_compile_options(cr_dem PRIVATE -fno-math-errno $<$<NOT:$<CONFIG:Debug>>:-O3>)

add_subdirectory(analysis)
add_subdirectory(kind)
if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
