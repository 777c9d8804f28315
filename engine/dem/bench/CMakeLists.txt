# DEM speed benchmark (not a test): dem_bench runs one packing; the driver
# bench_vs_lammps.py builds the packings with lmp and prints creepd beside
# lmp serial and mpirun -np 2 measured in the same run.
add_executable(dem_bench dem_bench.c)
target_link_libraries(dem_bench PRIVATE cr_dem cr_lammps)
