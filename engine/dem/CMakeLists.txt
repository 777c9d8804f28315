# cr_dem: the native DEM engine (dem.h): state, contact laws (contact/:
# the pair laws and the damping/restitution model), neighbour list,
# LAMMPS-order integrator on a thread team, HDF5 packing/checkpoint I/O.
# The LAMMPS data/dump files are engine/lammps (cr_lammps).  analysis/ (the
# measurements), angle/ (one inclination: spec, run, measure, result),
# prepare/ (packing preparation) and kind/ (the `dem` job kind) build on it.
add_library(cr_dem STATIC
  state.c params.c contact/contact.c contact/hertz_mindlin.c
  contact/hertz_mindlin_loop.c contact/hertz_mindlin_params.c contact/restitution.c rng.c
  perturb.c thread_pool.c neighbor.c screen.c sim.c packing_h5.c packing_check.c packing_wire.c checkpoint.c)
target_include_directories(cr_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/contact)
target_link_libraries(cr_dem PUBLIC cr_common cr_io Threads::Threads m)
# The hot loop is worth more than the default -O2 of RelWithDebInfo.
target_compile_options(cr_dem PRIVATE -fno-math-errno $<$<NOT:$<CONFIG:Debug>>:-O3>)

add_subdirectory(analysis)
add_subdirectory(angle)
add_subdirectory(prepare)
add_subdirectory(kind)
if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
