# The ctest suite.  Each area owns a subdirectory; labels say where a test
# runs: `sanitize` tests also run in the ASan+UBSan build, `lammps` tests run
# LAMMPS (`lmp`) as the reference, `physics` tests are the heavier checks.
# Every area is registered unconditionally: a missing directory fails
# configure.  Tests needing outside tools sit behind CREEPD_LAMMPS_TESTS,
# CREEPD_CONTRACT_TESTS and CREEPD_BROWSER_TESTS, checked here.
set(CREEPD_NODE_BIN ${PROJECT_SOURCE_DIR}/tests/node/node_modules/.bin CACHE PATH
    "Directory of the npm-installed test tools (redocly, prism, playwright)")
# Fail configure, naming the fix, unless option's outside tool is there:
# a program on PATH (from Debian's package), or an npm tool in CREEPD_NODE_BIN.
function(creepd_require_program option program package)
  find_program(CREEPD_${program}_PROGRAM ${program})
  if(NOT CREEPD_${program}_PROGRAM)
    message(FATAL_ERROR "${option} is ON but `${program}` is not on PATH: "
      "install Debian's ${package} (scripts/install-deps.sh --test-tools) or "
      "configure with -D${option}=OFF.")
  endif()
endfunction()
function(creepd_require_node_tool option tool)
  if(NOT EXISTS ${CREEPD_NODE_BIN}/${tool})
    message(FATAL_ERROR "${option} is ON but ${CREEPD_NODE_BIN}/${tool} "
      "is missing: run `bash scripts/install-deps.sh --test-tools`, point "
      "-DCREEPD_NODE_BIN at an installed node_modules/.bin, or configure with "
      "-D${option}=OFF.")
  endif()
endfunction()
if(CREEPD_LAMMPS_TESTS)
  creepd_require_program(CREEPD_LAMMPS_TESTS lmp lammps)
  creepd_require_program(CREEPD_LAMMPS_TESTS mpirun openmpi-bin)
endif()
if(CREEPD_CONTRACT_TESTS)
  creepd_require_program(CREEPD_CONTRACT_TESTS node nodejs)
  foreach(tool redocly prism)
    creepd_require_node_tool(CREEPD_CONTRACT_TESTS ${tool})
  endforeach()
endif()

# The browser tests (tests/web): Playwright from CREEPD_NODE_BIN drives
# Debian's headless Chromium, Puppeteer from there Debian's Firefox ESR.
if(CREEPD_BROWSER_TESTS)
  creepd_require_program(CREEPD_BROWSER_TESTS chromium chromium)
  creepd_require_program(CREEPD_BROWSER_TESTS node nodejs)
  creepd_require_node_tool(CREEPD_BROWSER_TESTS playwright)
  # The same journey in Firefox: Puppeteer (a library, no .bin entry)
  # drives Debian's firefox-esr over WebDriver BiDi.
  creepd_require_program(CREEPD_BROWSER_TESTS firefox-esr firefox-esr)
  creepd_require_node_tool(CREEPD_BROWSER_TESTS ../puppeteer-core/package.json)
  if(NOT EXISTS /usr/share/javascript/chart.js/chart.min.js)
    message(FATAL_ERROR "CREEPD_BROWSER_TESTS is ON but Chart.js is not installed: "
      "run `bash scripts/install-deps.sh` (Debian package libjs-chart.js).")
  endif()
endif()

foreach(area io landscape flux_fit server client dem lammps sweep python)
  add_subdirectory(${area})
endforeach()
if(CREEPD_CONTRACT_TESTS)
  add_subdirectory(contract)
endif()
if(CREEPD_BROWSER_TESTS)
  add_subdirectory(web)
endif()
# The fuzzing harnesses: replays of their seeds and regressions everywhere,
# bounded libFuzzer runs with CREEPD_FUZZ (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
