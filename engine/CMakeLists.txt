# engine/: pure computation (no HTTP, no SQL).  One static library per
# concern; the daemon, `creepd run` and the tests all link the same code.
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(landscape)
add_subdirectory(flux_fit)
add_subdirectory(dem)
add_subdirectory(lammps)
add_subdirectory(sweep)
