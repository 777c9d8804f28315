# engine/flux_fit: the "flux_fit" kind (flux_fit_kind.h: its adapter, SQL
# table and creepctl summary): flux-law fits to field (S, q) pairs by
# Levenberg-Marquardt (lm).  It evaluates the laws and reads the specs with
# the landscape engine's pieces.
add_library(cr_flux_fit STATIC lm.c flux_fit.c flux_fit_params.c flux_fit_kind.c
  flux_fit_tables.c flux_fit_format.c)
target_include_directories(cr_flux_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_flux_fit PUBLIC cr_landscape cr_common cr_io
                      PkgConfig::JANSSON m)
target_compile_definitions(cr_flux_fit PRIVATE
  CREEPD_VERSION="${PROJECT_VERSION}")
