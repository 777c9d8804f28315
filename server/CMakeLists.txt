# server/: creepd, the job daemon.  Everything but main.c goes into
# creepd_core so that the tests link the same code (and a test binary can add
# its own kinds through CREEPD_EXTRA_KINDS).
add_library(creepd_core STATIC
  api.c api_jobs.c api_packings.c api_system.c canon.c config.c datadir.c
  http.c job_json.c http_errors.c kinds.c log.c metrics.c packings.c
  job_runner.c router.c sha256.c signals.c spec_resolve.c store.c
  store_packings.c store_rows.c store_schema.c submission.c summaries.c
  summaries_sweep.c sweeps.c timeutil.c worker.c)
target_include_directories(creepd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(creepd_core PUBLIC CREEPD_VERSION="${PROJECT_VERSION}")
target_link_libraries(creepd_core PUBLIC cr_common cr_io PkgConfig::JANSSON
  PkgConfig::MHD PkgConfig::SQLITE Threads::Threads m)

# Engine libraries that provide kinds; kinds.c registers only what is built.
if(TARGET cr_landscape AND TARGET cr_flux_fit)
  target_link_libraries(creepd_core PUBLIC cr_landscape cr_flux_fit)
  target_compile_definitions(creepd_core PRIVATE CREEPD_HAVE_LANDSCAPE=1)
endif()
if(TARGET cr_dem_kind)   # engine/dem/kind: the CLI-only "dem" kind
  target_link_libraries(creepd_core PUBLIC cr_dem_kind)
  target_compile_definitions(creepd_core PRIVATE CREEPD_HAVE_DEM_KIND=1)
endif()
if(TARGET cr_dem)        # the DEM core's readers validate uploaded packings
  target_link_libraries(creepd_core PUBLIC cr_dem cr_lammps)
  target_compile_definitions(creepd_core PRIVATE CREEPD_HAVE_DEM=1)
endif()
if(TARGET cr_sweep)      # engine/sweep: the dem_sweep kind
  target_link_libraries(creepd_core PUBLIC cr_sweep)
  target_compile_definitions(creepd_core PRIVATE CREEPD_HAVE_SWEEP=1)
endif()

add_executable(creepd main.c)
target_link_libraries(creepd PRIVATE creepd_core)

if(CREEPD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
