# The OMPL waypoint planners, in two libraries:
#  - wayguide_planners_algorithms: ordering and connecting places among obstacles into a trackable
#    waypoint sequence (clearance, connector, ordering, plan). It takes typed input (PlanProblem,
#    PlanOptions) and knows nothing of the scenario schema: it links the core and OMPL only.
#  - wayguide_planners: the algorithms plus their side of the scenario file (scenario_planning:
#    `places:` and `planning:` read into the typed input; what `wayguide plan` writes). This is the
#    target the commands, the Python module and users link.
# The only targets that link OMPL; nothing in the core, config, scenario or app depends on them.
find_package(ompl REQUIRED CONFIG)
find_package(Boost REQUIRED)
set_property(GLOBAL APPEND PROPERTY WAYGUIDE_DEPENDENCY_VERSIONS "OMPL=${OMPL_VERSION}"
  "Boost=${Boost_VERSION}")

add_library(wayguide_planners_algorithms
  src/clearance.cpp src/connector.cpp src/ordering.cpp src/plan.cpp)
add_library(wayguide::planners_algorithms ALIAS wayguide_planners_algorithms)
target_include_directories(wayguide_planners_algorithms PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# OMPL stays private: no public header of this target includes it.
target_include_directories(wayguide_planners_algorithms SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(wayguide_planners_algorithms
  PUBLIC wayguide_core
  PRIVATE ${OMPL_LIBRARIES} Boost::boost)
target_compile_options(wayguide_planners_algorithms PRIVATE ${WAYGUIDE_WARNINGS})

add_library(wayguide_planners src/scenario_planning.cpp)
add_library(wayguide::planners ALIAS wayguide_planners)
target_link_libraries(wayguide_planners
  PUBLIC wayguide_planners_algorithms wayguide_scenario nlohmann_json::nlohmann_json yaml-cpp)
target_compile_options(wayguide_planners PRIVATE ${WAYGUIDE_WARNINGS})

# Installed beside wayguide_planners (the top-level CMakeLists installs that one and the headers).
set_target_properties(wayguide_planners_algorithms PROPERTIES EXPORT_NAME planners_algorithms)
target_include_directories(wayguide_planners_algorithms PUBLIC
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS wayguide_planners_algorithms EXPORT wayguideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
