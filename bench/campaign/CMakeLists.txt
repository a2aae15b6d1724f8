add_executable(bench_campaign campaign_bench.cpp)
target_link_libraries(bench_campaign PRIVATE wayguide_cli benchmark::benchmark)
target_compile_definitions(bench_campaign PRIVATE WAYGUIDE_REPO_DIR="${PROJECT_SOURCE_DIR}"
  WAYGUIDE_BINARY="$<TARGET_FILE:wayguide>")
add_dependencies(bench_campaign wayguide)
