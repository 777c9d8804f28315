# The ctest suite.  Each area owns a subdirectory; labels say where a test
# runs: `sanitize` tests also run in the ASan+UBSan build, `lammps` tests run
# LAMMPS (`lmp`) as the reference, `physics` tests are the heavier checks.
foreach(area io landscape flux_fit server client contract dem lammps sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
