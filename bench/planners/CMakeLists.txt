find_package(benchmark REQUIRED)
add_executable(bench_planners planning_bench.cpp)
target_link_libraries(bench_planners PRIVATE wayguide_planners benchmark::benchmark)
target_compile_definitions(bench_planners PRIVATE
  WAYGUIDE_FOREST_SCENARIO="${PROJECT_SOURCE_DIR}/experiments/forest/scenario.yaml")
