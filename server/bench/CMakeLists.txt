# server/bench: the daemon's load benchmark (built when CREEPD_BENCH is ON).
# Run: build/server/bench/creepd_bench --creepd build/tests/server/creepd-selftest
add_executable(creepd_bench creepd_bench.c)
target_link_libraries(creepd_bench PRIVATE PkgConfig::SQLITE Threads::Threads)

# The fair-share pick at 1k/10k/100k queued jobs (issue 14): the daemon's
# store_claim_next beside an O(n) one-query baseline, on the same database.
# Run: build/server/bench/fair_share_bench
add_executable(fair_share_bench fair_share_bench.c)
target_link_libraries(fair_share_bench PRIVATE creepd_core)
if(CREEPD_TESTS)
  # Keeps the benchmark working (claims, caps and requeues succeed on a small
  # queue); it prints figures and asserts no timing.
  add_test(NAME bench.fair_share_smoke
           COMMAND fair_share_bench --sizes 300 --users 10 --rounds 20)
  set_tests_properties(bench.fair_share_smoke PROPERTIES LABELS "server" TIMEOUT 120)
endif()
