# tests/lammps: the LAMMPS file and process pieces (engine/lammps) that need
# no LAMMPS binary: log parser, dump reader, deck writer, process runner.
add_executable(test_lammps_io test_lammps_io.c)
target_link_libraries(test_lammps_io PRIVATE cr_lammps PkgConfig::JANSSON)
target_include_directories(test_lammps_io PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME lammps.test_lammps_io COMMAND test_lammps_io)
set_tests_properties(lammps.test_lammps_io PROPERTIES LABELS "sanitize" TIMEOUT 60)
# The project's readers of LAMMPS data files and dumps as text, for the
# export tests (tests/server/test_final_state.py).
add_executable(lammps_cat lammps_cat.c)
target_link_libraries(lammps_cat PRIVATE cr_lammps cr_dem)
