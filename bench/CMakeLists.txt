find_package(benchmark REQUIRED)

add_executable(bench_simulator simulator_bench.cpp)
target_link_libraries(bench_simulator PRIVATE wayguide_io benchmark::benchmark)

foreach(part IN ITEMS mpc planners estimators campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if(part STREQUAL "campaign" OR TARGET wayguide_${part})
      add_subdirectory(${part})
    endif()
  endif()
endforeach()
