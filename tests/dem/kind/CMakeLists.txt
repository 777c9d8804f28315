# Tests of the `dem` kind (engine/dem/kind on engine/dem/angle) and of its
# JSON Schema against the engine-side validator.  `sanitize`: small runs.
set(DEM_SCHEMAS ${PROJECT_SOURCE_DIR}/schemas)

# The engine-side spec validator of the schema test.
add_executable(dem_validate_spec dem_validate_spec.c)
target_link_libraries(dem_validate_spec PRIVATE creepd_core cr_dem_kind)
target_include_directories(dem_validate_spec PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)

# A small prepared packing (300 grains, soft modulus) shared by the kind
# tests and the schema examples (packing.data / packing.h5 in this dir).
add_test(NAME dem_kind_packing
         COMMAND $<TARGET_FILE:dem_analysis_tool> prepare --grains 300 --lx-d 10 --ly-d 5
                 --E 5e5 --settle-s 1 --seed 3 --data packing.data --h5 packing.h5
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_kind_packing PROPERTIES LABELS sanitize TIMEOUT 300
                     FIXTURES_SETUP dem_packing)

add_test(NAME dem_kind_schema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dem_schema.py
                 ${DEM_SCHEMAS} $<TARGET_FILE:dem_validate_spec> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_kind_schema PROPERTIES LABELS sanitize TIMEOUT 120
                     FIXTURES_REQUIRED dem_packing)

add_executable(test_dem_kind test_dem_kind.c)
target_link_libraries(test_dem_kind PRIVATE cr_dem_kind)
target_include_directories(test_dem_kind PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME dem_kind_test_dem_kind COMMAND test_dem_kind
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_kind_test_dem_kind PROPERTIES LABELS sanitize TIMEOUT 600
                     FIXTURES_REQUIRED dem_packing)

# velocity_window "since_tilt": free grains across the periodic boundary,
# average_last unchanged, bit-identical resume (issue 13 item 4).
add_executable(test_since_tilt test_since_tilt.c)
target_link_libraries(test_since_tilt PRIVATE cr_dem_kind)
target_include_directories(test_since_tilt PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME dem_kind_test_since_tilt COMMAND test_since_tilt
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_kind_test_since_tilt PROPERTIES LABELS sanitize TIMEOUT 600
                     FIXTURES_REQUIRED dem_packing)
