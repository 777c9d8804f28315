# tests/server: unit tests of creepd's parts, and integration tests that run
# the real daemon over HTTP on a free loopback port in a temporary data
# directory.  creepd-selftest is creepd plus the test kinds (selftest_kind.c);
# the production creepd carries none.  All are fast and labelled `sanitize`,
# so the ASan+UBSan build runs them too (the Python drivers then exercise the
# sanitized daemon).

add_library(creepd_selftest_kinds STATIC selftest_kind.c)
target_include_directories(creepd_selftest_kinds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(creepd_selftest_kinds PUBLIC creepd_core)

add_executable(creepd-selftest ${PROJECT_SOURCE_DIR}/server/main.c)
target_compile_definitions(creepd-selftest PRIVATE CREEPD_EXTRA_KINDS=selftest_register_kinds)
target_link_libraries(creepd-selftest PRIVATE creepd_selftest_kinds creepd_core)

foreach(t test_sha256 test_canon test_router test_store test_api test_config
    test_json_oom test_http_head test_http_chunked test_events test_path_scrub
    test_sandbox_confine)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE creepd_selftest_kinds creepd_core)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  add_test(NAME server.${t} COMMAND ${t})
  set_tests_properties(server.${t} PROPERTIES LABELS "sanitize" TIMEOUT 120)
endforeach()
target_compile_definitions(test_config PRIVATE
  CREEPD_CONF_EXAMPLE="${PROJECT_SOURCE_DIR}/deploy/creepd.conf.example")
# The HDF5 upload reader's child, with the real creepd as the child.
add_executable(test_packing_sandbox test_packing_sandbox.c)
target_link_libraries(test_packing_sandbox PRIVATE creepd_core)
target_include_directories(test_packing_sandbox PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME server.test_packing_sandbox COMMAND test_packing_sandbox $<TARGET_FILE:creepd>)
set_tests_properties(server.test_packing_sandbox PROPERTIES LABELS "sanitize" TIMEOUT 120)

# Integration tests: /usr/bin/python3 (Debian's, with h5py and numpy).
# server_py_test(NAME LABELS TIMEOUT ARG...): server.NAME runs test_NAME.py
# with the arguments given.
function(server_py_test name labels timeout)
  add_test(NAME server.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py ${ARGN})
  set_tests_properties(server.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()
set(SELFTEST $<TARGET_FILE:creepd-selftest>)
set(CREEPCTL $<TARGET_FILE:creepctl>)
foreach(t http_basic http_bad_input fault_kill9 shutdown run_cli sql_docs)
  server_py_test(${t} "sanitize" 300 ${SELFTEST} ${PROJECT_SOURCE_DIR}/docs/daemon.md)
endforeach()
# Users, tokens and ownership; the shared server (creepctl for its token
# file, the users API, the socket and TLS).
foreach(t auth users_api socket tls)
  server_py_test(${t} "sanitize" 300 ${SELFTEST} ${CREEPCTL})
endforeach()
# Over TLS, which the gate terminates: its head deadline and shedding, and
# the strict HTTP layer (raw TLS requests), answers in the JSON error object.
server_py_test(tls_slow_clients "sanitize;fault" 300 ${SELFTEST})
server_py_test(tls_strict "sanitize;fault" 300 ${SELFTEST})
# GET /v1/events: order, resume, slow and closed clients, limits.
server_py_test(events "sanitize" 300 ${SELFTEST})
server_py_test(fair_share "sanitize" 300 ${SELFTEST})
# Array submissions, "after" (kill -9 included), queue position, list filters.
server_py_test(jobs_after "sanitize" 300 ${SELFTEST})
server_py_test(quotas "sanitize" 300 ${SELFTEST})
server_py_test(retention "sanitize;fault" 300 ${SELFTEST})
# The production binary, with its landscape kinds.
server_py_test(landscape_e2e "sanitize" 300 $<TARGET_FILE:creepd>)

# Packings and DEM sweeps through the production daemon (docs/daemon.md,
# "Packings" and "DEM sweeps").  Each sweep is 200 grains and two or three
# angles of a few thousand steps (sweep_presets queues its sweeps behind a
# landscape job and runs none); they fail in a creepd without the
# dem_sweep kind.  The kill -9 and cancel tests need angles that run for
# seconds, too slow for the unoptimised ASan build: label `fault` only.
foreach(t packings sweep_e2e sweep_bad_input sweep_presets)
  server_py_test(${t} "sanitize" 600 $<TARGET_FILE:creepd> ${PROJECT_SOURCE_DIR}/docs/daemon.md)
endforeach()
# Hostile packings (issue 15): physically absurd or size-lying uploads
# refused before anything is allocated or stored.
server_py_test(packings_hostile "sanitize;fault" 300 $<TARGET_FILE:creepd>)
# HDF5 uploads read in a child under memory and time limits (issue 15): the
# files that break the HDF5 library itself (hdf5-hostile/, the fuzzers'
# regressions) refused, the daemon flat and answering, no child left.  The
# child's HDF5 leak on corrupt object headers is the library's (the fuzzers'
# suppressions), suppressed in the children only: the daemon itself reads
# no uploaded HDF5 byte and runs with every leak reported.
server_py_test(packings_sandbox "sanitize;fault" 300 $<TARGET_FILE:creepd>)
set_tests_properties(server.packings_sandbox PROPERTIES ENVIRONMENT
  "CREEPD_SANDBOX_LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/fuzz/lsan-hdf5.supp")
# Landscape cost limits from the config file (issue 15).
server_py_test(landscape_limits "sanitize;fault" 120 $<TARGET_FILE:creepd>)
foreach(t sweep_kill9 sweep_cancel)
  server_py_test(${t} "fault" 600 $<TARGET_FILE:creepd>)
endforeach()

# The HTTP layer (docs/daemon.md, "Limits of the HTTP layer"): strict
# framing and origins; slow clients and connection floods from several
# loopback addresses; big results downloaded concurrently, the daemon's RSS
# read from /proc.  Each is bounded in time and count.
server_py_test(http_strict "sanitize" 300 ${SELFTEST})
# Chunked bodies read by the gate's relay: broken syntax, limits, deadline,
# good uploads, the Unix socket's caller.
server_py_test(http_strict_chunked "sanitize;fault" 300 ${SELFTEST})
server_py_test(http_slow_clients "sanitize;fault" 300 ${SELFTEST})
server_py_test(http_result_stream "fault" 300 ${SELFTEST})
# Result files that xarray (python3-xarray, python3-h5netcdf) opens with
# named dimensions, and their provenance attributes (docs/results-hdf5.md).
server_py_test(results_xarray "sanitize" 300 $<TARGET_FILE:creepd> ${PROJECT_SOURCE_DIR}/schemas/examples)
# HEAD and Range on stored files, GET /v1/openapi.yaml, result.csv exports.
server_py_test(exports "sanitize" 300 $<TARGET_FILE:creepd> ${PROJECT_SOURCE_DIR}/schemas/openapi.yaml
               ${PROJECT_SOURCE_DIR}/schemas/examples)
# creepctl fetch: X-Content-SHA256 checked, Range resumes, CSV exports.
server_py_test(fetch_resume "sanitize" 300 $<TARGET_FILE:creepd> ${CREEPCTL})
# creepctl fetch cut by a real kill -9 of the daemon mid-stream (a relay
# holds the stream), then resumed against the restarted daemon.
server_py_test(fetch_kill "sanitize;fault" 300 $<TARGET_FILE:creepd> ${CREEPCTL}
               ${PROJECT_SOURCE_DIR}/schemas/examples)
# A sweep angle's final state as LAMMPS data and dump files over the API,
# read back by the project's readers; with LAMMPS (label lammps) by
# read_data and read_dump too.
server_py_test(final_state "sanitize" 300 $<TARGET_FILE:creepd> ${CREEPCTL} $<TARGET_FILE:lammps_cat>)
if(CREEPD_LAMMPS_TESTS)
  add_test(NAME server.final_state_lammps
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_final_state.py
                   $<TARGET_FILE:creepd> ${CREEPCTL} $<TARGET_FILE:lammps_cat> --lammps)
  set_tests_properties(server.final_state_lammps PROPERTIES LABELS "lammps" TIMEOUT 300)
endif()
# Faults of the disk and the process (docs/daemon.md, "Faults: disk,
# signals, permissions"): tmpfs data directories filled, made read-only and
# deleted under the daemon, the landscape kind's HDF5 error before SIGTERM
# (the production binary).  Root only (mount); it fails, saying so, otherwise.
server_py_test(fault_disk "sanitize;fault" 300 ${SELFTEST} $<TARGET_FILE:creepd>)
set_tests_properties(server.fault_disk PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-hdf5-close.supp")
# SIGHUP reopens the log file; files 0640 or stricter (umask), no empty
# job directory, the 0.0.0.0 warning.
server_py_test(fault_signals "sanitize;fault" 300 ${SELFTEST})
server_py_test(permissions "sanitize" 300 ${SELFTEST})
