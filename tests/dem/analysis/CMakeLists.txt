# Tests of the DEM analysis library (cr_dem_analysis).  `sanitize`: fast,
# exact answers; `lammps`: statistics compared with the installed lmp.
# The packing preparation and the `dem` kind are tests/dem/prepare and
# tests/dem/kind; dem_analysis_tool (below) drives both sides.
set(DEM_TEST_COMMON ${PROJECT_SOURCE_DIR}/tests/common) # check.h

foreach(t test_depth_bins test_window test_transition test_sweep_analysis)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE cr_dem_analysis)
  target_include_directories(${t} PRIVATE ${DEM_TEST_COMMON})
  add_test(NAME dem_analysis_${t} COMMAND ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dem_analysis_${t} PROPERTIES LABELS sanitize TIMEOUT 120)
endforeach()

# Driver of the analysis side (prepare, run the kind, profiles from dumps).
add_executable(dem_analysis_tool dem_analysis_tool.c dump_reader.c)
target_link_libraries(dem_analysis_tool PRIVATE cr_dem_kind cr_dem_prepare)

# Statistics of the native engine against LAMMPS (flowing and creeping layer,
# same measurement code on both): ~25 s.
if(CREEPD_LAMMPS_TESTS)
  add_test(NAME dem_analysis_lammps_profiles
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_profiles.py
                   $<TARGET_FILE:dem_analysis_tool> ${CMAKE_CURRENT_BINARY_DIR}/lammps_profiles)
  set_tests_properties(dem_analysis_lammps_profiles PROPERTIES LABELS lammps TIMEOUT 300)
endif()
