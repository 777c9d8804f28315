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
    test_json_oom)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE creepd_selftest_kinds creepd_core)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  add_test(NAME server.${t} COMMAND ${t})
  set_tests_properties(server.${t} PROPERTIES LABELS "sanitize" TIMEOUT 120)
endforeach()
target_compile_definitions(test_config PRIVATE
  CREEPD_CONF_EXAMPLE="${PROJECT_SOURCE_DIR}/deploy/creepd.conf.example")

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
server_py_test(fair_share "sanitize" 300 ${SELFTEST})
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
# Landscape cost limits from the config file (issue 15).
server_py_test(landscape_limits "sanitize;fault" 120 $<TARGET_FILE:creepd>)
foreach(t sweep_kill9 sweep_cancel)
  server_py_test(${t} "fault" 600 $<TARGET_FILE:creepd>)
endforeach()
