# wayguide_planners: ordering and connecting waypoints among obstacles. The only target that
# links OMPL. It sits beside the guidance layer: it uses the core (Environment, Waypoint) and the
# io layer's YAML helpers, and nothing in the core or io depends on it.
find_package(ompl REQUIRED CONFIG)
find_package(Boost REQUIRED)

file(GLOB WAYGUIDE_PLANNERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wayguide_planners ${WAYGUIDE_PLANNERS_SOURCES})
add_library(wayguide::planners ALIAS wayguide_planners)
target_include_directories(wayguide_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# OMPL stays private: no public header of this target includes it.
target_include_directories(wayguide_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(wayguide_planners
  PUBLIC wayguide_core wayguide_scenario nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE ${OMPL_LIBRARIES} Boost::boost)
target_compile_options(wayguide_planners PRIVATE ${WAYGUIDE_WARNINGS})
