# cr_dem_kind: the `dem` job kind (one inclination from a packing), a thin
# adapter from the kind interface (kind.h) to the angle library (angle/).
add_library(cr_dem_kind STATIC dem_kind.c)
target_include_directories(cr_dem_kind PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_dem_kind PUBLIC cr_dem_angle cr_lammps cr_dem
                      cr_common cr_io)
