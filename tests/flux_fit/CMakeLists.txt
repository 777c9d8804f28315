# tests/flux_fit: the flux_fit kind recovers known laws from seeded
# synthetic data with honest error bars, and the Table S1 preset.  The
# kind's schema and canonical form are checked with the landscape kind's
# (tests/landscape: test_kind_api, schema_agreement).
add_executable(ff_test_flux_fit test_flux_fit.c)
target_link_libraries(ff_test_flux_fit PRIVATE cr_flux_fit)
target_include_directories(ff_test_flux_fit PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/landscape  # test_common.h
  ${PROJECT_SOURCE_DIR}/tests/common)    # check.h
add_test(NAME flux_fit.test_flux_fit COMMAND ff_test_flux_fit)
set_tests_properties(flux_fit.test_flux_fit PROPERTIES LABELS "sanitize;landscape"
                     TIMEOUT 300)
