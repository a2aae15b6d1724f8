# wayguide_mpc: the MPC guidance, the only target that links Ipopt (docs/mpc.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
set_property(GLOBAL APPEND PROPERTY WAYGUIDE_DEPENDENCY_VERSIONS "Ipopt=${IPOPT_VERSION}")

file(GLOB WAYGUIDE_MPC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wayguide_mpc ${WAYGUIDE_MPC_SOURCES})
add_library(wayguide::mpc ALIAS wayguide_mpc)
target_include_directories(wayguide_mpc
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Ipopt stays PRIVATE: no public header includes it, so users of the target never see its
# include paths or its -DHAVE_CSTDDEF.
target_link_libraries(wayguide_mpc PUBLIC wayguide_scenario wayguide_core PRIVATE PkgConfig::IPOPT)
target_compile_options(wayguide_mpc PRIVATE ${WAYGUIDE_WARNINGS})
# The MPC's guidance laws, listed from its sources and registered with the command's.
wayguide_plugin_list(wayguide_mpc FUNCTION wayguide_mpc_guidance_laws
  REGISTRY ::wayguide::scenario::GuidanceRegistry MACRO WAYGUIDE_GUIDANCE_LAW
  INCLUDE wayguide/scenario/guidance_registry.hpp SOURCES ${WAYGUIDE_MPC_SOURCES})
wayguide_add_guidance_laws(wayguide_mpc_guidance_laws)
