# tests/sweep: the dem_sweep kind and its LAMMPS backend (the LAMMPS file
# and process pieces it drives are tests/lammps).  `sanitize`: fast,
# no LAMMPS (also run in the ASan build); `lammps`: runs lmp / mpirun;
# `fault`: kill -9 of a child process (release build only).
# A missing source fails configure: the suite never shrinks silently.
function(sweep_test name labels timeout)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE cr_sweep)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  add_test(NAME sweep.${name} COMMAND ${name})
  set_tests_properties(sweep.${name} PROPERTIES LABELS "${labels}"
                       TIMEOUT ${timeout})
endfunction()

sweep_test(test_sweep_spec "sanitize" 60)
sweep_test(test_sweep_kind "sanitize" 300)
sweep_test(test_sweep_resume "sanitize" 600)
sweep_test(test_sweep_tilt "sanitize" 60)
sweep_test(test_sweep_chain "sanitize" 600)
# it compares the neighbour list's contact history of two sims directly
target_include_directories(test_sweep_chain PRIVATE ${PROJECT_SOURCE_DIR}/engine/dem)
sweep_test(test_sweep_kill9 "fault" 300)
sweep_test(test_sweep_walls "sanitize" 600)
# the presets against specs written out by hand, and under small and raised limits
sweep_test(test_sweep_presets "sanitize" 60)
target_compile_definitions(test_sweep_presets PRIVATE
  CREEPD_STUDY_SPEC="${PROJECT_SOURCE_DIR}/docs/paper-reproduction/specs/flat-walls-18d.json")
if(CREEPD_LAMMPS_TESTS)
  sweep_test(test_lammps_backend "lammps" 240)
  sweep_test(test_sweep_lammps "lammps" 300)
  # the same comparison between flat side walls (boundary p f fm, yplane)
  add_test(NAME sweep.test_sweep_lammps_walls COMMAND test_sweep_lammps walls)
  set_tests_properties(sweep.test_sweep_lammps_walls PROPERTIES LABELS "lammps"
                       TIMEOUT 300)
endif()

# Schema and engine agree on schemas/examples/dem_sweep-*.json.
add_executable(sweep_validate_spec sweep_validate_spec.c)
target_link_libraries(sweep_validate_spec PRIVATE creepd_core cr_sweep)
target_include_directories(sweep_validate_spec PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME sweep.schema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_schema.py
                 ${PROJECT_SOURCE_DIR}/schemas $<TARGET_FILE:sweep_validate_spec>
                 ${CMAKE_CURRENT_BINARY_DIR}/schema-work)
set_tests_properties(sweep.schema PROPERTIES LABELS "sanitize" TIMEOUT 120)

# One set of contact rules: the dem and dem_sweep validators, the engine's
# dem_params_check and both schemas agree on the edge values.
add_executable(contact_check_tool contact_check_tool.c)
target_link_libraries(contact_check_tool PRIVATE cr_dem)
add_test(NAME sweep.contact_rules
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_contact_rules.py
                 ${PROJECT_SOURCE_DIR}/schemas $<TARGET_FILE:dem_validate_spec>
                 $<TARGET_FILE:sweep_validate_spec> $<TARGET_FILE:contact_check_tool>
                 ${CMAKE_CURRENT_BINARY_DIR}/contact-rules-work)
set_tests_properties(sweep.contact_rules PROPERTIES LABELS "sanitize" TIMEOUT 120)
