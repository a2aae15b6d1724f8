# Tests of wayguide_estimators. Fixtures are in tests/data/ (small excerpts of real logs
# with their licences); nothing here reads outside the repository.
find_package(GTest REQUIRED)
file(GLOB WAYGUIDE_ESTIMATORS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(wayguide_estimators_tests ${WAYGUIDE_ESTIMATORS_TEST_SOURCES})
wayguide_test_program(wayguide_estimators_tests)
target_link_libraries(wayguide_estimators_tests PRIVATE wayguide_estimators GTest::gtest_main)
# The unit tests of the fits' internals (channel_fit.hpp) reach into estimators/src.
target_include_directories(wayguide_estimators_tests PRIVATE ${PROJECT_SOURCE_DIR}/estimators/src)
target_compile_definitions(wayguide_estimators_tests PRIVATE
  WAYGUIDE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
include(GoogleTest)
# The closed-loop tests share one identified 6-DOF flight (a static fixture, ≈ 2 s, ≈ 100 s
# under the sanitizers): one process runs them all, instead of one process per test, each
# identifying the flight again.
# Tests whose claim is statistical (a structure chosen from a 20 s log, twelve fits each) are
# labelled `accuracy`: the sanitizer pass of .ci/run leaves them out (`ctest -LE accuracy`;
# 4 minutes each there), since the same code runs under the sanitizers in
# IdentifyCommand.WritesModelAndFiguresFromAWayguideLog and IdentifyFailClosed.*, which fit the
# same twelve structures.
set(WAYGUIDE_ACCURACY_TESTS "StructureSelection.FindsTheLagThatMadeTheLog:StructureSelection.KeepsThePaperStructureWhenItMadeTheLog")
gtest_discover_tests(wayguide_estimators_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "-IdentificationClosedLoop.*:${WAYGUIDE_ACCURACY_TESTS}")
gtest_discover_tests(wayguide_estimators_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "${WAYGUIDE_ACCURACY_TESTS}" PROPERTIES LABELS accuracy)
add_test(NAME IdentificationClosedLoop.SharedIdentifiedFlight
  COMMAND wayguide_estimators_tests "--gtest_filter=IdentificationClosedLoop.*")
# The closed-loop tests fly the 6-DOF simulator and log through app's timeseries writer;
# The command test drives `wayguide identify` through wayguide_cli (src/cli).
target_link_libraries(wayguide_estimators_tests PRIVATE wayguide_cli)
