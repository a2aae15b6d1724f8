# Tests of the MPC guidance (wayguide_mpc): model, derivatives, Ipopt's derivative checker,
# registry parsing, the key tables of docs/mpc.md and closed-loop flights in the common simulator.
add_executable(wayguide_mpc_tests
  model_test.cpp
  problem_test.cpp
  register_test.cpp
  guidance_test.cpp
  field_tables_test.cpp)
wayguide_test_program(wayguide_mpc_tests)
# mpc/src for the private Ipopt adapter (its header does not include Ipopt), used by the
# derivative-checker test.
target_include_directories(wayguide_mpc_tests PRIVATE ${PROJECT_SOURCE_DIR}/mpc/src)
# tests/ for docs_block.hpp, which checks the generated key tables of docs/mpc.md.
target_include_directories(wayguide_mpc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(wayguide_mpc_tests PRIVATE WAYGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(wayguide_mpc_tests PRIVATE wayguide_mpc GTest::gtest_main)
gtest_discover_tests(wayguide_mpc_tests DISCOVERY_TIMEOUT 60)
