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
set(SERVER_PY_TESTS http_basic http_bad_input fault_kill9 shutdown run_cli sql_docs)
foreach(t ${SERVER_PY_TESTS})
  add_test(NAME server.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
                   $<TARGET_FILE:creepd-selftest> ${PROJECT_SOURCE_DIR}/docs/daemon.md)
  set_tests_properties(server.${t} PROPERTIES LABELS "sanitize" TIMEOUT 300)
endforeach()
# Users, tokens and ownership (creepctl for its token file).
add_test(NAME server.auth
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_auth.py
                 $<TARGET_FILE:creepd-selftest> $<TARGET_FILE:creepctl>)
set_tests_properties(server.auth PROPERTIES LABELS "sanitize" TIMEOUT 300)
add_test(NAME server.fair_share
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fair_share.py
                 $<TARGET_FILE:creepd-selftest>)
set_tests_properties(server.fair_share PROPERTIES LABELS "sanitize" TIMEOUT 300)
add_test(NAME server.quotas
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_quotas.py
                 $<TARGET_FILE:creepd-selftest>)
set_tests_properties(server.quotas PROPERTIES LABELS "sanitize" TIMEOUT 300)
add_test(NAME server.retention
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_retention.py
                 $<TARGET_FILE:creepd-selftest>)
set_tests_properties(server.retention PROPERTIES LABELS "sanitize;fault" TIMEOUT 300)
add_test(NAME server.users_api
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_users_api.py
                 $<TARGET_FILE:creepd-selftest> $<TARGET_FILE:creepctl>)
set_tests_properties(server.users_api PROPERTIES LABELS "sanitize" TIMEOUT 300)
add_test(NAME server.socket
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_socket.py
                 $<TARGET_FILE:creepd-selftest> $<TARGET_FILE:creepctl>)
set_tests_properties(server.socket PROPERTIES LABELS "sanitize" TIMEOUT 300)
add_test(NAME server.tls
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tls.py
                 $<TARGET_FILE:creepd-selftest> $<TARGET_FILE:creepctl>)
set_tests_properties(server.tls PROPERTIES LABELS "sanitize" TIMEOUT 300)
# The production binary, with its landscape kinds.
add_test(NAME server.landscape_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_landscape_e2e.py
                 $<TARGET_FILE:creepd>)
set_tests_properties(server.landscape_e2e PROPERTIES LABELS "sanitize" TIMEOUT 300)

# Packings and DEM sweeps through the production daemon (docs/daemon.md,
# "Packings" and "DEM sweeps").  Each sweep is 200 grains and two or three
# angles of a few thousand steps (sweep_presets queues its sweeps behind a
# landscape job and runs none); they fail in a creepd without the
# dem_sweep kind.  The kill -9 and cancel tests need angles that run for
# seconds, too slow for the unoptimised ASan build: label `fault` only.
foreach(t packings sweep_e2e sweep_bad_input sweep_presets)
  add_test(NAME server.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
                   $<TARGET_FILE:creepd> ${PROJECT_SOURCE_DIR}/docs/daemon.md)
  set_tests_properties(server.${t} PROPERTIES LABELS "sanitize" TIMEOUT 600)
endforeach()
foreach(t sweep_kill9 sweep_cancel)
  add_test(NAME server.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
                   $<TARGET_FILE:creepd>)
  set_tests_properties(server.${t} PROPERTIES LABELS "fault" TIMEOUT 600)
endforeach()
