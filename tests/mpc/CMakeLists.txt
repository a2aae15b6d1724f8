# Tests of the MPC guidance (wayguide_mpc): model, derivatives, Ipopt's derivative checker,
# registry parsing and closed-loop flights in the common simulator.
add_executable(wayguide_mpc_tests
  model_test.cpp
  problem_test.cpp
  register_test.cpp
  guidance_test.cpp)
# mpc/src for the private Ipopt adapter (its header does not include Ipopt), used by the
# derivative-checker test.
target_include_directories(wayguide_mpc_tests PRIVATE ${PROJECT_SOURCE_DIR}/mpc/src)
target_link_libraries(wayguide_mpc_tests PRIVATE wayguide_mpc GTest::gtest_main)
gtest_discover_tests(wayguide_mpc_tests DISCOVERY_TIMEOUT 60)
