# Tests of the planners. wayguide_planner_algorithm_tests (ordering against brute force, exact
# segment clearance, planned sequences, connecting and its errors) links the algorithms alone:
# that it links at all shows they need nothing of the scenario, config or app layers.
# wayguide_planner_tests: the scenario keys and their docs table, limits, missions written and
# read back, and the forest flown by the AGSMC.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(wayguide_planner_algorithm_tests clearance_test.cpp ordering_test.cpp plan_test.cpp)
wayguide_test_program(wayguide_planner_algorithm_tests)
target_link_libraries(wayguide_planner_algorithm_tests PRIVATE wayguide_planners_algorithms
  GTest::gtest_main)
gtest_discover_tests(wayguide_planner_algorithm_tests DISCOVERY_TIMEOUT 60)

add_executable(wayguide_planner_tests forest_test.cpp limits_test.cpp mission_roundtrip_test.cpp
  planning_keys_test.cpp field_tables_test.cpp)
wayguide_test_program(wayguide_planner_tests)
target_link_libraries(wayguide_planner_tests PRIVATE wayguide_planners wayguide_cli GTest::gtest_main)
# tests/ for docs_block.hpp, which checks the generated key table of docs/planning.md.
target_include_directories(wayguide_planner_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(wayguide_planner_tests PRIVATE
  WAYGUIDE_FOREST_SCENARIO="${PROJECT_SOURCE_DIR}/experiments/forest/scenario.yaml"
  WAYGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wayguide_planner_tests DISCOVERY_TIMEOUT 60)
