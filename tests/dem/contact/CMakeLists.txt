# Tests of the contact laws and the damping/restitution model
# (engine/dem/contact).  Fast, no LAMMPS: also run in the ASan build.
add_executable(test_dem_restitution test_dem_restitution.c)
target_link_libraries(test_dem_restitution PRIVATE dem_test_support)
add_test(NAME test_dem_restitution COMMAND test_dem_restitution)
set_tests_properties(test_dem_restitution PROPERTIES LABELS "sanitize;dem" TIMEOUT 300)
