# creepctl: the command-line client (C, libcurl, jansson).  Everything but
# main.c is in a static library so that tests/client links the same code.
add_library(creepctl_core STATIC
  cli.c http.c api.c format_job.c format_result.c progress.c wait.c
  commands.c fetch.c token.c users.c)
target_include_directories(creepctl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The kind registry (server/kinds.c) brings each kind's result summary.
target_link_libraries(creepctl_core PUBLIC creepd_kinds PkgConfig::CURL PkgConfig::JANSSON m)

add_executable(creepctl main.c)
target_link_libraries(creepctl PRIVATE creepctl_core)
install(TARGETS creepctl RUNTIME DESTINATION bin)
