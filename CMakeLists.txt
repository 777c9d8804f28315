# creepd: a simulation daemon for granular creep (DEM) and hillslope evolution.
# Top-level build: engine/ (pure computation), server/ (creepd), client/
# (creepctl), tests/ (ctest).  Everything comes from Debian 12 packages.
cmake_minimum_required(VERSION 3.25)
project(creepd VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(CREEPD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CREEPD_TESTS "Build the test suite" ON)
option(CREEPD_BENCH "Build the benchmarks" ON)
# Tests that need tools outside the build.  ON by default, and configure
# fails when a tool is missing: a suite never shrinks without being asked.
option(CREEPD_LAMMPS_TESTS "Register the tests that run LAMMPS (lmp, mpirun)" ON)
option(CREEPD_CONTRACT_TESTS "Register the API contract tests (node, Redocly CLI, Prism)" ON)
option(CREEPD_BROWSER_TESTS "Register the web page's browser tests (Playwright with Debian's chromium, Puppeteer with Debian's firefox-esr)" ON)

# -Wformat-truncation is off: bounded snprintf into fixed buffers (error
# messages, JSON paths) truncates on purpose, and GCC 12 cannot tell.
add_compile_options(-Wall -Wextra -Werror -D_GNU_SOURCE)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-format-truncation)
endif()
if(CREEPD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer harnesses (tests/fuzz): clang only.  Everything is built with
# the fuzzer's coverage instrumentation and ASan+UBSan, so this is a build
# tree of its own (scripts/test.sh: build-fuzz).
option(CREEPD_FUZZ "Build the libFuzzer harnesses and their bounded runs (clang)" OFF)
if(CREEPD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CREEPD_FUZZ needs clang (CC=clang); this is ${CMAKE_C_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd)
# The gate's TLS server (server/http_tls.c); libmicrohttpd sees plaintext.
pkg_check_modules(GNUTLS REQUIRED IMPORTED_TARGET gnutls)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(CURL REQUIRED IMPORTED_TARGET libcurl)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
# The high-level library's H5DS (dimension scales of result files); Debian
# ships it beside libhdf5 without a pkg-config file of its own.
find_library(CREEPD_HDF5_HL NAMES hdf5_serial_hl hdf5_hl HINTS ${HDF5_LIBRARY_DIRS} REQUIRED)

enable_testing()
add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(client)
if(CREEPD_TESTS)
  add_subdirectory(tests)
endif()
