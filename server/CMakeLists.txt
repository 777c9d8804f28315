# server/: creepd, the job daemon.  Everything but main.c goes into
# creepd_core so that the tests link the same code (and a test binary can add
# its own kinds through CREEPD_EXTRA_KINDS).
add_library(creepd_core STATIC
  api.c api_export.c api_files.c api_final_state.c api_jobs.c api_packings.c api_system.c canon.c config.c datadir.c
  http.c http_gate.c http_head.c http_chunked.c http_relay.c http_tls.c job_json.c http_errors.c log.c metrics.c packings.c
  packing_sandbox.c sandbox_confine.c
  disk_health.c outcomes.c path_scrub.c
  job_runner.c result_stamp.c router.c signals.c text_buf.c spec_resolve.c store.c store_jobs.c
  store_export.c store_kinds.c store_packings.c store_rows.c store_schema.c submission.c
  summaries.c timeutil.c worker.c auth.c token.c users.c user_admin.c audit.c request_id.c quota.c store_quota.c
  store_purge.c purge.c retention.c gc.c api_users.c
  peer_auth.c tls.c
  events.c job_events.c api_events.c http_events.c web.c api_summary.c result_summary.c)
target_include_directories(creepd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(creepd_core PUBLIC CREEPD_VERSION="${PROJECT_VERSION}")
# GET /v1/openapi.yaml: the API document, embedded at build time.
set(CREEPD_OPENAPI ${PROJECT_SOURCE_DIR}/schemas/openapi.yaml)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/openapi_doc.c
  COMMAND ${CMAKE_COMMAND} -DIN=${CREEPD_OPENAPI} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/openapi_doc.c
          -DNAME=creepd_openapi_yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${CREEPD_OPENAPI} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding schemas/openapi.yaml")
target_sources(creepd_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/openapi_doc.c)
# The web page (web.c): its files in the source tree, for a daemon run from
# its build tree; installed ones (share/creepd/web beside bin/) come first.
target_compile_definitions(creepd_core PRIVATE
  CREEPD_WEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}/web"
  CREEPD_CHARTJS_PATH="/usr/share/javascript/chart.js/chart.min.js")
target_link_libraries(creepd_core PUBLIC cr_common cr_io PkgConfig::JANSSON
  PkgConfig::MHD PkgConfig::GNUTLS PkgConfig::SQLITE Threads::Threads m)

# The kind registry and the engine libraries that provide kinds, all always
# built: landscape (cr_landscape), flux_fit (cr_flux_fit), the CLI-only "dem"
# kind (cr_dem_kind), dem_sweep (cr_sweep).  Its own library: creepctl links
# it too, for the kinds' result summaries.
add_library(creepd_kinds STATIC kinds.c)
target_include_directories(creepd_kinds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(creepd_kinds PUBLIC cr_common PkgConfig::JANSSON
  cr_landscape cr_flux_fit cr_dem_kind cr_sweep)
# The DEM core's readers validate uploaded packings.
target_link_libraries(creepd_core PUBLIC creepd_kinds cr_dem cr_lammps)

add_executable(creepd main.c)
target_link_libraries(creepd PRIVATE creepd_core)
install(TARGETS creepd RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION share/creepd/web)

if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
