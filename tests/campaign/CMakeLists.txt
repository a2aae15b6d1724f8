# Campaign tests: guidance-law contracts, the new laws end to end, Dryden statistics, the
# measurement model, campaign determinism across -j, --resume, the report script's numbers, and
# the quick mode of every shipped experiment.
add_executable(wayguide_campaign_tests
  guidance_contract_test.cpp disturbance_test.cpp campaign_test.cpp global_term_test.cpp
  shard_test.cpp)
target_link_libraries(wayguide_campaign_tests PRIVATE wayguide_app GTest::gtest_main)
target_compile_definitions(wayguide_campaign_tests PRIVATE
  WAYGUIDE_REPO_DIR="${PROJECT_SOURCE_DIR}"
  WAYGUIDE_BINARY="$<TARGET_FILE:wayguide>")
add_dependencies(wayguide_campaign_tests wayguide)
gtest_discover_tests(wayguide_campaign_tests DISCOVERY_TIMEOUT 60)
