# tests/landscape: the landscape and flux_fit kinds against exact solutions,
# conservation, each other, bad input, and the JSON Schemas (the fits'
# synthetic-data test is tests/flux_fit).
# Label "sanitize": fast enough for the ASan+UBSan build too.
get_filename_component(LS_REPO ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

add_executable(ls_run_spec run_spec.c)
target_link_libraries(ls_run_spec PRIVATE cr_landscape cr_flux_fit)
add_executable(ls_validate_spec validate_spec.c)
target_link_libraries(ls_validate_spec PRIVATE cr_landscape cr_flux_fit)

foreach(t test_flux_law test_steady_state test_linear_analytic
          test_explicit_implicit test_kind_api test_json_oom test_landscape_limits)
  add_executable(ls_${t} ${t}.c)
  target_link_libraries(ls_${t} PRIVATE cr_landscape cr_flux_fit)
  target_include_directories(ls_${t} PRIVATE ${LS_REPO}/tests/common) # check.h
  add_test(NAME landscape.${t} COMMAND ls_${t})
  set_tests_properties(landscape.${t} PROPERTIES LABELS "sanitize;landscape"
                       TIMEOUT 300)
endforeach()

add_test(NAME landscape.schema_agreement
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py
                 $<TARGET_FILE:ls_validate_spec> ${LS_REPO}/schemas)
add_test(NAME landscape.h5_layout
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_h5.py
                 $<TARGET_FILE:ls_run_spec> ${LS_REPO}/schemas/examples)
set_tests_properties(landscape.schema_agreement landscape.h5_layout
                     PROPERTIES LABELS "sanitize;landscape" TIMEOUT 300)
