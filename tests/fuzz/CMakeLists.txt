# tests/fuzz: libFuzzer harnesses of what reads hostile input (issue 15):
# the spec validators of the three kinds, the LAMMPS data reader, the HDF5
# packing reader, the reader of the HDF5 upload child's answer
# (packing_wire) and the HTTP request path below libmicrohttpd.  Each has
# a seed corpus (corpus/NAME) and the inputs that once crashed it
# (regressions/NAME).
#
# Every build replays both through each harness (fuzz.NAME.replay, a plain
# main: GCC has no libFuzzer), in the ASan build too.  With CREEPD_FUZZ=ON
# (clang; scripts/test.sh turns it on when clang is installed) each harness
# is also a libFuzzer binary, and fuzz.NAME runs it for
# CREEPD_FUZZ_SECONDS (default 30) from the seeds, new inputs going to the
# build tree's corpus, never to the repository's.
set(CREEPD_FUZZ_SECONDS 30 CACHE STRING "seconds of each bounded libFuzzer run in ctest")
# A fixed seed starts every run from the same sequence of inputs, but the
# run is bounded by time, so a faster machine goes further (CI once found
# a fault of HDF5's own at input 8,712 that a run here had not reached).
# What a run may find is therefore judged, not assumed away: each bounded
# run goes through bounded_run.py, which fails on any fault of creepd's
# and lets pass, printed, only the faults of HDF5 1.10.8 itself that the
# daemon contains in its sandboxed reader (bounded_run.py says how it
# tells them apart; fuzz.bounded_run tests that it does).  Exploring is a
# run with another seed (-DCREEPD_FUZZ_SEED=0: libFuzzer picks one);
# what it finds becomes a regression, replayed by every build, or, for
# HDF5's own faults, a file of tests/server/hdf5-hostile/.
set(CREEPD_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the bounded runs in ctest (0: random)")

set(FUZZ_LIBS_spec cr_landscape cr_flux_fit cr_sweep)
set(FUZZ_LIBS_lammps_data cr_lammps cr_dem)
set(FUZZ_LIBS_packing_h5 cr_dem)
set(FUZZ_LIBS_packing_wire cr_dem)
set(FUZZ_LIBS_http creepd_core)
# HDF5's own leak on corrupt object headers (lsan-hdf5.supp says which);
# suppressions match whole allocation stacks, and libhdf5 has no frame
# pointers: the slow unwinder.
# HDF5 also sizes its metadata buffers from the file (a local heap of
# 154 GB: regressions/packing_h5/hdf5-local-heap-154gb.h5; of some GB,
# which ASan takes over 10 s to map and unmap where glibc takes 0.1 s:
# hdf5-local-heap-slow-under-asan.h5).  Allocations above 1 GB return NULL
# to it (as glibc does for what the machine cannot hold), and HDF5 fails
# the open; creepd's own are bounded far below by its checks.
set(hdf5_leaks "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-hdf5.supp"
    "ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=1024")
set(FUZZ_ENV_packing_h5 ${hdf5_leaks})
set(FUZZ_ENV_http ${hdf5_leaks})
set(FUZZ_MALLOC_MB_packing_h5 2048)
# The harnesses that open hostile HDF5 files in process: HDF5's own faults
# there are the library's, contained in the daemon (bounded_run.py).
set(FUZZ_CONTAINED_packing_h5 libhdf5)
set(FUZZ_CONTAINED_http libhdf5)
set(FUZZ_MALLOC_MB_http 2048)

# The inputs as the harnesses read them, in the build tree: text inputs as
# they are, binary ones (HDF5 files) kept in the repository as base64 text
# (NAME.b64) and decoded here, so that no binary file is tracked.
function(fuzz_inputs src dst)
  file(REMOVE_RECURSE ${dst})
  file(MAKE_DIRECTORY ${dst})
  file(GLOB inputs CONFIGURE_DEPENDS ${src}/*)
  foreach(in ${inputs})
    get_filename_component(leaf ${in} NAME)
    if(leaf MATCHES "^(.+)\\.b64$")
      execute_process(COMMAND base64 -d ${in} OUTPUT_FILE ${dst}/${CMAKE_MATCH_1}
                      RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "cannot decode the fuzz input ${in}")
      endif()
    elseif(NOT leaf STREQUAL ".gitkeep")
      file(COPY ${in} DESTINATION ${dst})
    endif()
  endforeach()
endfunction()

foreach(name spec lammps_data packing_h5 http packing_wire)
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/inputs/corpus/${name})
  set(regressions ${CMAKE_CURRENT_BINARY_DIR}/inputs/regressions/${name})
  fuzz_inputs(${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${seeds})
  fuzz_inputs(${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${regressions})
  add_executable(fuzz_replay_${name} fuzz_${name}.c fuzz_file.c replay_main.c)
  target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_replay_${name} PRIVATE ${FUZZ_LIBS_${name}})
  add_test(NAME fuzz.${name}.replay COMMAND fuzz_replay_${name} ${seeds} ${regressions})
  set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS "sanitize;fault" TIMEOUT 120
                       ENVIRONMENT "${FUZZ_ENV_${name}}")
  if(CREEPD_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.c fuzz_file.c)
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_${name} PRIVATE ${FUZZ_LIBS_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${work})
    set(malloc_mb 1024)
    if(FUZZ_MALLOC_MB_${name})
      set(malloc_mb ${FUZZ_MALLOC_MB_${name}})
    endif()
    set(contained "")
    if(FUZZ_CONTAINED_${name})
      set(contained --contained ${FUZZ_CONTAINED_${name}})
    endif()
    add_test(NAME fuzz.${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bounded_run.py
                     --artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name} ${contained} --
                     $<TARGET_FILE:fuzz_${name}> -max_total_time=${CREEPD_FUZZ_SECONDS}
                     -seed=${CREEPD_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048
                     -malloc_limit_mb=${malloc_mb} ${work} ${seeds} ${regressions})
    math(EXPR limit "${CREEPD_FUZZ_SECONDS} * 3 + 60")
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "fault;fuzz" TIMEOUT ${limit}
                         ENVIRONMENT "${FUZZ_ENV_${name}}")
  endif()
endforeach()

# bounded_run.py's verdicts on planted faults (fuzz_selftest.c): every
# fault of creepd's fails a run, HDF5's own (the hdf5-hostile/ files
# through fuzz_packing_h5) passes, printed.
if(CREEPD_FUZZ)
  add_executable(fuzz_selftest fuzz_selftest.c)
  target_link_libraries(fuzz_selftest PRIVATE PkgConfig::HDF5)
  target_link_options(fuzz_selftest PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz.bounded_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bounded_run.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/bounded_run.py $<TARGET_FILE:fuzz_selftest>
                   $<TARGET_FILE:fuzz_packing_h5> ${PROJECT_SOURCE_DIR}/tests/server/hdf5-hostile
                   ${CMAKE_CURRENT_BINARY_DIR}/selftest)
  set_tests_properties(fuzz.bounded_run PROPERTIES LABELS "fault;fuzz" TIMEOUT 300
                       ENVIRONMENT "${hdf5_leaks}")
endif()
