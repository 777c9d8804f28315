# server/: creepd, the job daemon.  Everything but main.c goes into
# creepd_core so that the tests link the same code (and a test binary can add
# its own kinds through CREEPD_EXTRA_KINDS).
add_library(creepd_core STATIC
  api.c api_jobs.c api_packings.c api_system.c canon.c config.c datadir.c
  http.c job_json.c http_errors.c log.c metrics.c packings.c disk_health.c outcomes.c path_scrub.c
  job_runner.c router.c sha256.c signals.c spec_resolve.c store.c store_jobs.c
  store_kinds.c store_packings.c store_rows.c store_schema.c submission.c
  summaries.c timeutil.c worker.c auth.c token.c users.c user_admin.c audit.c request_id.c quota.c store_quota.c
  store_purge.c purge.c retention.c gc.c api_users.c
  peer_auth.c tls.c)
target_include_directories(creepd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(creepd_core PUBLIC CREEPD_VERSION="${PROJECT_VERSION}")
target_link_libraries(creepd_core PUBLIC cr_common cr_io PkgConfig::JANSSON
  PkgConfig::MHD PkgConfig::SQLITE Threads::Threads m)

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

if(CREEPD_BENCH)
  add_subdirectory(bench)
endif()
