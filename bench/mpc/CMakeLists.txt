# Solve-time benchmarks of the MPC guidance over the paper flight (docs/mpc.md).
add_executable(bench_mpc mpc_bench.cpp)
target_link_libraries(bench_mpc PRIVATE wayguide_mpc benchmark::benchmark)
