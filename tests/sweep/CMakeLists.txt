# tests/sweep: the dem_sweep kind and its LAMMPS backend (the LAMMPS file
# and process pieces it drives are tests/lammps).  `sanitize`: fast,
# no LAMMPS (also run in the ASan build); `lammps`: runs lmp / mpirun;
# `fault`: kill -9 of a child process (release build only).
if(NOT TARGET cr_sweep)
  return()
endif()

# Each test is registered only once its source exists, so that configure
# never breaks while tests are being written.
function(sweep_test name labels timeout)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
    return()
  endif()
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE cr_sweep)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  add_test(NAME sweep.${name} COMMAND ${name})
  set_tests_properties(sweep.${name} PROPERTIES LABELS "${labels}"
                       TIMEOUT ${timeout})
endfunction()

sweep_test(test_sweep_spec "sanitize" 60)
sweep_test(test_lammps_backend "lammps" 240)
sweep_test(test_sweep_kind "sanitize" 300)
sweep_test(test_sweep_resume "sanitize" 600)
sweep_test(test_sweep_kill9 "fault" 300)
sweep_test(test_sweep_lammps "lammps" 300)

# Schema and engine agree on schemas/examples/dem_sweep-*.json.
add_executable(sweep_validate_spec sweep_validate_spec.c)
target_link_libraries(sweep_validate_spec PRIVATE creepd_core cr_sweep)
add_test(NAME sweep.schema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_schema.py
                 ${PROJECT_SOURCE_DIR}/schemas $<TARGET_FILE:sweep_validate_spec>
                 ${CMAKE_CURRENT_BINARY_DIR}/schema-work)
set_tests_properties(sweep.schema PROPERTIES LABELS "sanitize" TIMEOUT 120)
