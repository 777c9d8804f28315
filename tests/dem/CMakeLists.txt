# Tests of the native DEM engine (cr_dem).  `sanitize`: fast, no LAMMPS, run
# in the ASan build too; `lammps`: compared with the installed lmp (LAMMPS
# 29 Sep 2021, Debian package lammps), on a packing lmp builds first.
add_library(dem_test_support STATIC dem_test.c)
target_link_libraries(dem_test_support PUBLIC cr_dem cr_lammps)
target_include_directories(dem_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/tests/common) # check.h

# Command-line driver: the LAMMPS comparisons run it beside lmp.
add_executable(dem_tool dem_tool.c)
target_link_libraries(dem_tool PRIVATE dem_test_support)

foreach(t test_dem_energy test_dem_neighbor test_dem_checkpoint test_dem_io
    test_dem_perturb test_dem_perturb_sparse test_dem_walls test_packing_wire)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE dem_test_support)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES LABELS "sanitize;dem" TIMEOUT 300)
endforeach()

# Allocation failures in the rebuild: the engine's allocations go through
# the test's wrappers.
add_executable(test_dem_oom test_dem_oom.c)
target_link_libraries(test_dem_oom PRIVATE dem_test_support)
target_link_options(test_dem_oom PRIVATE
  "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
add_test(NAME test_dem_oom COMMAND test_dem_oom)
set_tests_properties(test_dem_oom PROPERTIES LABELS "sanitize;dem" TIMEOUT 300)

# Hostile packings and runaway grains (issue 15): refused or ended with an
# error naming the grain, never a hang (an alarm inside turns one into a
# failure).
add_executable(test_dem_hostile test_dem_hostile.c)
target_link_libraries(test_dem_hostile PRIVATE dem_test_support)
add_test(NAME test_dem_hostile COMMAND test_dem_hostile)
set_tests_properties(test_dem_hostile PROPERTIES LABELS "sanitize;dem;fault" TIMEOUT 120)

if(CREEPD_LAMMPS_TESTS)
  set(DEM_LAMMPS_WORK ${CMAKE_CURRENT_BINARY_DIR}/lammps_work)
  foreach(c prep forces trajectory floor walls data restitution)
    add_test(NAME dem_lammps_${c}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dem_lammps.py
              --tool $<TARGET_FILE:dem_tool> --work ${DEM_LAMMPS_WORK} ${c})
    set_tests_properties(dem_lammps_${c} PROPERTIES LABELS "lammps;dem"
                         TIMEOUT 300)
    if(c STREQUAL "prep")
      set_tests_properties(dem_lammps_prep PROPERTIES
                           FIXTURES_SETUP dem_lammps_packing)
    elseif(NOT c STREQUAL "restitution" AND NOT c STREQUAL "walls")
      set_tests_properties(dem_lammps_${c} PROPERTIES
                           FIXTURES_REQUIRED dem_lammps_packing)
    endif()
  endforeach()
endif()

foreach(part contact analysis prepare kind)
  add_subdirectory(${part})
endforeach()
