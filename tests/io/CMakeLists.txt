# tests/io: the shared file I/O (engine/io): the atomic commit of HDF5 and
# plain files, including its failure paths.  Fast: also run under ASan.
add_executable(test_h5_atomic test_h5_atomic.c)
target_link_libraries(test_h5_atomic PRIVATE cr_io)
target_include_directories(test_h5_atomic PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
add_test(NAME io.test_h5_atomic COMMAND test_h5_atomic)
set_tests_properties(io.test_h5_atomic PROPERTIES LABELS "sanitize" TIMEOUT 60)
