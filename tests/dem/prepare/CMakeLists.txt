# Tests of the packing preparation (engine/dem/prepare, cr_dem_prepare).
add_executable(test_prepare test_prepare.c)
target_link_libraries(test_prepare PRIVATE cr_dem_prepare)
target_include_directories(test_prepare PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME dem_prepare_test_prepare COMMAND test_prepare)
set_tests_properties(dem_prepare_test_prepare PROPERTIES LABELS sanitize TIMEOUT 300)
