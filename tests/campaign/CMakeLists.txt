# Campaign tests: guidance-law contracts, the new laws end to end, Dryden statistics, the
# measurement model, campaign determinism across -j, --resume, the report script's numbers, and
# the quick mode of every shipped experiment.
add_executable(wayguide_campaign_tests
  guidance_contract_test.cpp disturbance_test.cpp campaign_test.cpp global_term_test.cpp
  shard_test.cpp registered_law_test.cpp envelope_test.cpp field_walk_test.cpp
  example_law/proportional_guidance.cpp)
wayguide_test_program(wayguide_campaign_tests)
target_link_libraries(wayguide_campaign_tests PRIVATE wayguide_cli GTest::gtest_main)
# A law registered from the test binary, listed the way the libraries' are (cmake/plugins.cmake).
wayguide_plugin_list(wayguide_campaign_tests FUNCTION wayguide_test_guidance_laws
  REGISTRY ::wayguide::scenario::GuidanceRegistry MACRO WAYGUIDE_GUIDANCE_LAW
  INCLUDE wayguide/scenario/guidance_registry.hpp
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/example_law/proportional_guidance.cpp)
target_compile_definitions(wayguide_campaign_tests PRIVATE
  WAYGUIDE_REPO_DIR="${PROJECT_SOURCE_DIR}"
  WAYGUIDE_BINARY="$<TARGET_FILE:wayguide>")
add_dependencies(wayguide_campaign_tests wayguide)
gtest_discover_tests(wayguide_campaign_tests DISCOVERY_TIMEOUT 60)

# A real scheduler and the GNU parallel recipe (scripts/slurm/): a single-node SLURM cluster on
# localhost flies the quick comparison campaign as a job array of shards and merges it; skipped
# (exit status 77, with the reason) where SLURM or GNU parallel cannot run.
add_test(NAME Slurm.JobArrayOfShardsMergesToTheSingleMachineRunsCsv
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_campaign_test.sh $<TARGET_FILE:wayguide>
    ${PROJECT_SOURCE_DIR})
# Both labelled `external` (their subject is the scheduler's recipe; the sanitizer pass leaves
# them out, and runs the shards and the merge in CampaignShards.* and CampaignProcesses.*).
set_tests_properties(Slurm.JobArrayOfShardsMergesToTheSingleMachineRunsCsv PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS external)
add_test(NAME Slurm.GnuParallelRecipeMergesToTheSingleMachineRunsCsv
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/parallel_recipe_test.sh $<TARGET_FILE:wayguide>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.GnuParallelRecipeMergesToTheSingleMachineRunsCsv PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS external)
