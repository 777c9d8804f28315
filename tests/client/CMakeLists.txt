# Tests of creepctl.  Unit tests (label sanitize) run on canned JSON with no
# daemon; the end-to-end tests start a real creepd.
set(CLIENT_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

foreach(t cli format progress suggest)
  add_executable(test_client_${t} test_${t}.c)
  target_link_libraries(test_client_${t} PRIVATE creepctl_core)
  target_include_directories(test_client_${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  add_test(NAME client_unit_${t} COMMAND test_client_${t} ${CLIENT_TEST_DATA})
  if(t STREQUAL "format")  # a kind registered by a test: its own summary
    target_link_libraries(test_client_${t} PRIVATE creepd_selftest_kinds)
  endif()
  set_tests_properties(client_unit_${t} PROPERTIES LABELS sanitize TIMEOUT 60)
endforeach()

# Exit codes that need no daemon: usage errors and an unreachable server.
add_test(NAME client_exit_codes_offline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes_offline.sh $<TARGET_FILE:creepctl>)
set_tests_properties(client_exit_codes_offline PROPERTIES LABELS sanitize TIMEOUT 60)

# End to end against the real daemon (needs the landscape kind).
add_test(NAME client_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/client_e2e.sh $<TARGET_FILE:creepctl>
                 $<TARGET_FILE:creepd> ${PROJECT_SOURCE_DIR})
set_tests_properties(client_e2e PROPERTIES LABELS sanitize TIMEOUT 180)
add_test(NAME client_curl_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/curl_examples.sh $<TARGET_FILE:creepd>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(client_curl_examples PROPERTIES LABELS sanitize TIMEOUT 180)
