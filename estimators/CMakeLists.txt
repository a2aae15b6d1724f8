# wayguide_estimators: closed-loop identification from flight logs.
# The only target that links Ceres. It depends on the core (Eigen), config (atomic writes, number
# formatting) and yaml-cpp (column mappings), never on scenario/, app/ or cli/.
find_package(Ceres 2.0 REQUIRED)
set_property(GLOBAL APPEND PROPERTY WAYGUIDE_DEPENDENCY_VERSIONS "Ceres=${Ceres_VERSION}")

file(GLOB WAYGUIDE_ESTIMATORS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wayguide_estimators ${WAYGUIDE_ESTIMATORS_SOURCES})
add_library(wayguide::estimators ALIAS wayguide_estimators)
target_include_directories(wayguide_estimators PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayguide_estimators
  PUBLIC wayguide_core
  PRIVATE wayguide_config Ceres::ceres yaml-cpp Threads::Threads)
if(DEFINED WAYGUIDE_WARNINGS)
  target_compile_options(wayguide_estimators PRIVATE ${WAYGUIDE_WARNINGS})
endif()
# The log formats: the WAYGUIDE_LOG_FORMAT lines of the readers' sources.
wayguide_plugin_list(wayguide_estimators FUNCTION wayguide_estimators_log_formats
  REGISTRY ::wayguide::estimators::LogFormatRegistry MACRO WAYGUIDE_LOG_FORMAT
  INCLUDE wayguide/estimators/log_formats.hpp SOURCES ${WAYGUIDE_ESTIMATORS_SOURCES})
