find_package(benchmark REQUIRED)

# The closed-loop step beside its two anchors on the same vehicle, in one program so that one run
# measures them side by side: a minimal hand-written Eigen plant with a PD loop, and MuJoCo's RK4
# step (only where MuJoCo is installed: Debian's libmujoco-dev).
add_executable(bench_simulator simulator_bench.cpp anchors/eigen_anchor_bench.cpp)
target_link_libraries(bench_simulator PRIVATE wayguide_app benchmark::benchmark)
# Found by header and library rather than Debian's mujocoConfig.cmake, whose imported target names
# /usr/include/libqhull_r/ (a package libmujoco-dev does not depend on), which fails the configure.
find_path(WAYGUIDE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(WAYGUIDE_MUJOCO_LIBRARY mujoco)
if(WAYGUIDE_MUJOCO_INCLUDE_DIR AND WAYGUIDE_MUJOCO_LIBRARY)
  target_sources(bench_simulator PRIVATE anchors/mujoco_anchor_bench.cpp)
  target_include_directories(bench_simulator SYSTEM PRIVATE ${WAYGUIDE_MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_simulator PRIVATE ${WAYGUIDE_MUJOCO_LIBRARY})
else()
  message(STATUS "wayguide: bench_simulator without the MuJoCo anchor (install libmujoco-dev)")
endif()

# A 10 km, 500-waypoint mission flown to its end: time per step and peak memory (bench/mission_bench.cpp).
add_executable(bench_mission mission_bench.cpp)
target_link_libraries(bench_mission PRIVATE wayguide_app)

foreach(part IN ITEMS mpc planners estimators campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if(part STREQUAL "campaign" OR TARGET wayguide_${part})
      add_subdirectory(${part})
    endif()
  endif()
endforeach()
