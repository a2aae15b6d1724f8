# Tests of wayguide_planners: ordering against brute force, exact segment clearance, planned
# sequences written as missions, connecting and its errors, and the forest flown by the AGSMC.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB WAYGUIDE_PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(wayguide_planner_tests ${WAYGUIDE_PLANNER_TESTS})
target_link_libraries(wayguide_planner_tests PRIVATE wayguide_planners wayguide_cli GTest::gtest_main)
target_compile_definitions(wayguide_planner_tests PRIVATE
  WAYGUIDE_FOREST_SCENARIO="${PROJECT_SOURCE_DIR}/experiments/forest/scenario.yaml")
gtest_discover_tests(wayguide_planner_tests DISCOVERY_TIMEOUT 60)
