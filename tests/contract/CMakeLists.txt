# API contract tests: schemas/openapi.yaml linted by Redocly, and the real
# creepd checked against it through Prism proxies.  Both need the npm tools
# in CREEPD_NODE_BIN (tests/node, scripts/install-deps.sh --test-tools);
# tests/CMakeLists.txt fails configure without them unless
# CREEPD_CONTRACT_TESTS is OFF.
add_test(NAME contract_openapi_lint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openapi_lint.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(contract_openapi_lint PROPERTIES
  LABELS contract TIMEOUT 120 ENVIRONMENT CREEPD_NODE_BIN=${CREEPD_NODE_BIN})

add_test(NAME contract_prism_proxy
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/prism_proxy.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:creepd>)
# sanitize: in the ASan build this drives the sanitized daemon through
# every endpoint and error path.
set_tests_properties(contract_prism_proxy PROPERTIES
  LABELS "contract;sanitize" TIMEOUT 300 ENVIRONMENT CREEPD_NODE_BIN=${CREEPD_NODE_BIN})
