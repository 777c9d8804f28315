# cr_dem_angle: one inclination of a packing, shared by the `dem` kind and
# the dem_sweep kind: the spec readers of the contact, measurement and
# analysis blocks (dem_spec), an angle's window and analysis
# (dem_angle_measure), the one-angle run with checkpoints (dem_angle) and
# its result output (dem_result).
add_library(cr_dem_angle STATIC dem_spec.c dem_angle_measure.c dem_angle.c dem_result.c)
target_include_directories(cr_dem_angle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_dem_angle PUBLIC cr_dem cr_dem_analysis cr_common cr_io)
