# engine/landscape: 1D hillslope evolution under the glassy (and classic)
# flux laws: the "landscape" kind (landscape_kind.h; the "flux_fit" kind,
# which uses its flux laws and spec readers, is engine/flux_fit).  Pure
# computation; output through cr_io.
add_library(cr_landscape STATIC
  flux_law.c hillslope.c landscape_params.c landscape_presets.c json_util.c
  stepper.c stepper_implicit.c integrate.c steady_exact.c field_compare.c
  landscape_output.c landscape_limits.c landscape_kind.c landscape_tables.c landscape_format.c)
target_include_directories(cr_landscape PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_landscape PUBLIC cr_common cr_io PkgConfig::JANSSON m)
target_compile_definitions(cr_landscape PRIVATE
  CREEPD_VERSION="${PROJECT_VERSION}")

if(CREEPD_BENCH)
  add_executable(bench_landscape bench/bench_landscape.c)
  target_link_libraries(bench_landscape PRIVATE cr_landscape)
endif()
