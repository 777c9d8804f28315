# cr_dem_prepare: packing preparation (insert, rain, relax, frozen base).
add_library(cr_dem_prepare STATIC prepare.c)
target_include_directories(cr_dem_prepare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_dem_prepare PUBLIC cr_dem cr_lammps)
