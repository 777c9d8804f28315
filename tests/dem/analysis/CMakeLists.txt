# Tests of the DEM analysis library (cr_dem_analysis), the packing
# preparation and the `dem` kind.  `sanitize`: fast, exact answers or small
# runs; `lammps`: statistics compared with the installed lmp.
set(DEM_SCHEMAS ${PROJECT_SOURCE_DIR}/schemas)
set(DEM_TEST_COMMON ${PROJECT_SOURCE_DIR}/tests/common) # check.h

foreach(t test_depth_bins test_window test_transition test_sweep_analysis)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE cr_dem_analysis)
  target_include_directories(${t} PRIVATE ${DEM_TEST_COMMON})
  add_test(NAME dem_analysis_${t} COMMAND ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem_analysis_${t} PROPERTIES LABELS sanitize TIMEOUT 120)
endforeach()

# Driver of the analysis side (prepare, run the kind, profiles from dumps)
# and the engine-side spec validator of the schema test.
add_executable(dem_analysis_tool dem_analysis_tool.c dump_reader.c)
target_link_libraries(dem_analysis_tool PRIVATE cr_dem_kind)
add_executable(dem_validate_spec dem_validate_spec.c)
target_link_libraries(dem_validate_spec PRIVATE creepd_core cr_dem_kind)

# A small prepared packing (300 grains, soft modulus) shared by the kind
# tests and the schema examples (packing.data / packing.h5 in this dir).
add_test(NAME dem_analysis_packing
         COMMAND dem_analysis_tool prepare --grains 300 --lx-d 10 --ly-d 5
                 --E 5e5 --settle-s 1 --seed 3 --data packing.data --h5 packing.h5
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_analysis_packing PROPERTIES LABELS sanitize TIMEOUT 300
                     FIXTURES_SETUP dem_packing)

add_test(NAME dem_analysis_schema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dem_schema.py
                 ${DEM_SCHEMAS} $<TARGET_FILE:dem_validate_spec> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_analysis_schema PROPERTIES LABELS sanitize TIMEOUT 120
                     FIXTURES_REQUIRED dem_packing)

add_executable(test_prepare test_prepare.c)
target_link_libraries(test_prepare PRIVATE cr_dem_prepare)
target_include_directories(test_prepare PRIVATE ${DEM_TEST_COMMON})
add_test(NAME dem_analysis_test_prepare COMMAND test_prepare)
set_tests_properties(dem_analysis_test_prepare PROPERTIES LABELS sanitize TIMEOUT 300)

add_executable(test_dem_kind test_dem_kind.c)
target_link_libraries(test_dem_kind PRIVATE cr_dem_kind)
target_include_directories(test_dem_kind PRIVATE ${DEM_TEST_COMMON})
add_test(NAME dem_analysis_test_dem_kind COMMAND test_dem_kind
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem_analysis_test_dem_kind PROPERTIES LABELS sanitize TIMEOUT 600
                     FIXTURES_REQUIRED dem_packing)

# Statistics of the native engine against LAMMPS (flowing and creeping layer,
# same measurement code on both): ~25 s.
if(CREEPD_LAMMPS_TESTS)
  add_test(NAME dem_analysis_lammps_profiles
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_profiles.py
                   $<TARGET_FILE:dem_analysis_tool> ${CMAKE_CURRENT_BINARY_DIR}/lammps_profiles)
  set_tests_properties(dem_analysis_lammps_profiles PROPERTIES LABELS lammps TIMEOUT 300)
endif()
