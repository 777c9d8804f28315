# cr_lammps: everything that speaks LAMMPS's files and runs its binary: data
# files and text dumps of a dem_state (lammps_io, declared in dem.h), the
# deck writer, the dump and thermo-log readers, and the process runner.
# The sweep's LAMMPS backend (engine/sweep/lammps_backend) drives these; it
# stays in cr_sweep because it implements the sweep's angle interface.
add_library(cr_lammps STATIC
  lammps_io.c lammps_deck.c lammps_log.c lammps_dump.c lammps_proc.c)
target_include_directories(cr_lammps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cr_lammps PUBLIC cr_dem cr_common cr_io m)
# lammps_io.c keeps the flags it had in cr_dem.
set_source_files_properties(lammps_io.c PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;$<$<NOT:$<CONFIG:Debug>>:-O3>")
