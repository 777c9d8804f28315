# The ctest suite.  Each area owns a subdirectory; labels say where a test
# runs: `sanitize` tests also run in the ASan+UBSan build, `lammps` tests run
# LAMMPS (`lmp`) as the reference, `physics` tests are the heavier checks.
# Every area is registered unconditionally: a missing directory fails
# configure.  Tests needing outside tools sit behind CREEPD_LAMMPS_TESTS and
# CREEPD_CONTRACT_TESTS, checked here.
if(CREEPD_LAMMPS_TESTS)
  foreach(tool lmp mpirun)
    find_program(CREEPD_${tool}_PROGRAM ${tool})
    if(NOT CREEPD_${tool}_PROGRAM)
      message(FATAL_ERROR "CREEPD_LAMMPS_TESTS is ON but `${tool}` is not on PATH: "
        "install it (Debian packages lammps, openmpi-bin) or configure with "
        "-DCREEPD_LAMMPS_TESTS=OFF to build without the `lammps` tests.")
    endif()
  endforeach()
endif()
if(CREEPD_CONTRACT_TESTS)
  set(CREEPD_NODE_BIN ${PROJECT_SOURCE_DIR}/tests/node/node_modules/.bin CACHE PATH
      "Directory of the npm-installed contract test tools (redocly, prism)")
  find_program(CREEPD_node_PROGRAM node)
  if(NOT CREEPD_node_PROGRAM)
    message(FATAL_ERROR "CREEPD_CONTRACT_TESTS is ON but `node` is not on PATH: "
      "install Debian's nodejs or configure with -DCREEPD_CONTRACT_TESTS=OFF.")
  endif()
  foreach(tool redocly prism)
    if(NOT EXISTS ${CREEPD_NODE_BIN}/${tool})
      message(FATAL_ERROR "CREEPD_CONTRACT_TESTS is ON but ${CREEPD_NODE_BIN}/${tool} "
        "is missing: run `bash scripts/install-deps.sh --test-tools`, point "
        "-DCREEPD_NODE_BIN at an installed node_modules/.bin, or configure with "
        "-DCREEPD_CONTRACT_TESTS=OFF.")
    endif()
  endforeach()
endif()

foreach(area io landscape flux_fit server client dem lammps sweep)
  add_subdirectory(${area})
endforeach()
if(CREEPD_CONTRACT_TESTS)
  add_subdirectory(contract)
endif()
# The fuzzing harnesses: replays of their seeds and regressions everywhere,
# bounded libFuzzer runs with CREEPD_FUZZ (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
