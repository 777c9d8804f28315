# File I/O shared by the engines and the daemon: HDF5 helpers and atomic
# (write, fsync, rename) commits, of plain files and of HDF5 files.
add_library(cr_io STATIC h5util.c h5_scales.c atomic_file.c h5_atomic.c)
target_include_directories(cr_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_io PUBLIC cr_common PkgConfig::HDF5 ${CREEPD_HDF5_HL} Threads::Threads)
