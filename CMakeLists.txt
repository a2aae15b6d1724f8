cmake_minimum_required(VERSION 3.21)
project(wayguide VERSION 0.1.0 LANGUAGES CXX)

# ---- options --------------------------------------------------------------------------------
# Tests and benchmarks are built by default only when wayguide is the top-level project, not when
# another project pulls it in with add_subdirectory or FetchContent.
option(WAYGUIDE_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WAYGUIDE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(WAYGUIDE_WITH_MPC "Build the Ipopt MPC guidance (mpc/)" ON)
option(WAYGUIDE_WITH_PLANNERS "Build the OMPL waypoint planners (planners/)" ON)
option(WAYGUIDE_WITH_ESTIMATORS "Build the Ceres closed-loop identification (estimators/)" ON)
option(WAYGUIDE_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(WAYGUIDE_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(WAYGUIDE_WITH_PYTHON "Build the Python bindings (python/, pybind11) when pybind11 is found" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(WAYGUIDE_SANITIZE)
  # -g1: line tables, all that a sanitizer's symbolised stack trace needs; full debug information
  # made the instrumented build about a quarter slower to compile.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

set(WAYGUIDE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
include(cmake/plugins.cmake)

# ---- version and build provenance ------------------------------------------------------------
set(WAYGUIDE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(cmake/version.hpp.in ${WAYGUIDE_GENERATED}/include/wayguide/version.hpp @ONLY)
# build_info.cpp (the commit, the build type, the compiler and the libraries' versions) is
# written once every optional target has said which library it links (below, after them).
set(WAYGUIDE_BUILD_INFO_CPP ${WAYGUIDE_GENERATED}/build_info.cpp)
set_property(GLOBAL APPEND PROPERTY WAYGUIDE_DEPENDENCY_VERSIONS "Eigen=${Eigen3_VERSION}"
  "yaml-cpp=${yaml-cpp_VERSION}" "nlohmann_json=${nlohmann_json_VERSION}" "fmt=${fmt_VERSION}"
  "CLI11=${CLI11_VERSION}")

# ---- Python bindings: decided first, because a Python extension needs every static library
# compiled position-independent. Not with the sanitizers: an extension under ASan would need the
# runtime preloaded into the interpreter.
set(WAYGUIDE_PYTHON OFF)
if(WAYGUIDE_WITH_PYTHON AND NOT WAYGUIDE_SANITIZE)
  # Debian's interpreter (the one numpy is installed for), not whichever python3 is first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(WAYGUIDE_PYTHON ON)
  else()
    message(STATUS "wayguide: no Python bindings (install pybind11-dev and python3-dev)")
  endif()
endif()

# ---- the core: math → vehicle → control → guidance → sim. Eigen only. -----------------------
file(GLOB WAYGUIDE_CORE_SOURCES CONFIGURE_DEPENDS
  src/math/*.cpp src/vehicle/*.cpp src/control/*.cpp src/guidance/*.cpp src/sim/*.cpp)
add_library(wayguide_core ${WAYGUIDE_CORE_SOURCES} ${WAYGUIDE_BUILD_INFO_CPP})
add_library(wayguide::core ALIAS wayguide_core)
target_include_directories(wayguide_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${WAYGUIDE_GENERATED}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wayguide_core PUBLIC Eigen3::Eigen)
target_compile_options(wayguide_core PRIVATE ${WAYGUIDE_WARNINGS})

# ---- config: YAML with file:line:key errors, atomic writes, subprocesses ------------------------
# Small and free of the simulator: every target may link it.
file(GLOB WAYGUIDE_CONFIG_SOURCES CONFIGURE_DEPENDS src/config/*.cpp)
add_library(wayguide_config ${WAYGUIDE_CONFIG_SOURCES})
add_library(wayguide::config ALIAS wayguide_config)
target_include_directories(wayguide_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wayguide_config PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt)
target_compile_options(wayguide_config PRIVATE ${WAYGUIDE_WARNINGS})

# ---- scenario: the scenario schema, disturbances from files, the guidance registry, model and
# mission files --------------------------------------------------------------------------------
file(GLOB WAYGUIDE_SCENARIO_SOURCES CONFIGURE_DEPENDS src/scenario/*.cpp)
add_library(wayguide_scenario ${WAYGUIDE_SCENARIO_SOURCES})
add_library(wayguide::scenario ALIAS wayguide_scenario)
target_link_libraries(wayguide_scenario PUBLIC wayguide_core wayguide_config yaml-cpp
  nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(wayguide_scenario PRIVATE ${WAYGUIDE_WARNINGS})
# The core's guidance laws and disturbances: the WAYGUIDE_GUIDANCE_LAW and WAYGUIDE_DISTURBANCE
# lines of the scenario layer's sources.
wayguide_plugin_list(wayguide_scenario FUNCTION wayguide_core_guidance_laws
  REGISTRY ::wayguide::scenario::GuidanceRegistry MACRO WAYGUIDE_GUIDANCE_LAW
  INCLUDE wayguide/scenario/guidance_registry.hpp SOURCES ${WAYGUIDE_SCENARIO_SOURCES})
wayguide_plugin_list(wayguide_scenario FUNCTION wayguide_core_disturbances
  REGISTRY ::wayguide::scenario::DisturbanceRegistry MACRO WAYGUIDE_DISTURBANCE
  INCLUDE wayguide/scenario/disturbance_registry.hpp SOURCES ${WAYGUIDE_SCENARIO_SOURCES})
# The paper's scenario file is built in as the default scenario, so the two cannot drift apart.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/experiments/paper/scenario.yaml WAYGUIDE_PAPER_YAML)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario.inc.tmp
  "constexpr const char* kPaperScenarioYaml = R\"wayguide(${WAYGUIDE_PAPER_YAML})wayguide\";\n")
file(COPY_FILE ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario.inc.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_scenario.inc ONLY_IF_DIFFERENT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS experiments/paper/scenario.yaml)
target_include_directories(wayguide_scenario PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# ---- app: flights and their result files, result folders, campaigns and shards, interrupts ---
file(GLOB WAYGUIDE_APPLICATION_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_library(wayguide_app ${WAYGUIDE_APPLICATION_SOURCES})
add_library(wayguide::app ALIAS wayguide_app)
target_link_libraries(wayguide_app PUBLIC wayguide_scenario nlohmann_json::nlohmann_json
  Threads::Threads)
target_compile_options(wayguide_app PRIVATE ${WAYGUIDE_WARNINGS})

# wayguide::io, the one library these three were, stays as their sum for projects that link it.
add_library(wayguide_io INTERFACE)
add_library(wayguide::io ALIAS wayguide_io)
target_link_libraries(wayguide_io INTERFACE wayguide_app)
foreach(lib IN ITEMS core config scenario app io)
  set_target_properties(wayguide_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()

# ---- targets that each confine one heavy dependency ------------------------------------------
if(WAYGUIDE_WITH_MPC AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpc/CMakeLists.txt)
  add_subdirectory(mpc)
endif()
if(WAYGUIDE_WITH_PLANNERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planners/CMakeLists.txt)
  add_subdirectory(planners)
endif()
if(WAYGUIDE_WITH_ESTIMATORS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimators/CMakeLists.txt)
  add_subdirectory(estimators)
endif()

# ---- build provenance (manifest.json): written now, and the commit re-read at every build; the
# file changes (and one file recompiles) only when something in it does.
get_property(WAYGUIDE_DEPENDENCY_VERSIONS GLOBAL PROPERTY WAYGUIDE_DEPENDENCY_VERSIONS)
string(REPLACE ";" "," WAYGUIDE_DEPENDENCY_LIST "${WAYGUIDE_DEPENDENCY_VERSIONS}")
set(WAYGUIDE_BUILD_FLAGS "${CMAKE_BUILD_TYPE}")
if(WAYGUIDE_SANITIZE)
  string(APPEND WAYGUIDE_BUILD_FLAGS "+sanitizers")
endif()
set(WAYGUIDE_BUILD_INFO_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
  -DOUT=${WAYGUIDE_BUILD_INFO_CPP} -DBUILD_TYPE=${WAYGUIDE_BUILD_FLAGS}
  "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  "-DDEPENDENCIES=${WAYGUIDE_DEPENDENCY_LIST}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_build_info.cmake)
execute_process(COMMAND ${WAYGUIDE_BUILD_INFO_COMMAND})
add_custom_target(wayguide_build_info COMMAND ${WAYGUIDE_BUILD_INFO_COMMAND}
  BYPRODUCTS ${WAYGUIDE_BUILD_INFO_CPP} VERBATIM)
add_dependencies(wayguide_core wayguide_build_info)

# ---- the commands (src/cli) and the `wayguide` executable ------------------------------------
# src/cli/*.cpp except main.cpp form wayguide_cli, which the end-to-end tests link too. The files
# of a command that needs an optional target are compiled only when that target is built; every
# command, law and scenario step registers itself with one line (cmake/plugins.cmake).
set(WAYGUIDE_CLI_NEEDS_estimators src/cli/cmd_identify.cpp)
set(WAYGUIDE_CLI_NEEDS_planners src/cli/cmd_plan.cpp src/cli/plan_hook.cpp)
# `run` first: the commands are added (and listed in --help) in the order of these files.
set(WAYGUIDE_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/cmd_run.cpp)
file(GLOB WAYGUIDE_APP_GLOB CONFIGURE_DEPENDS src/cli/*.cpp)
list(APPEND WAYGUIDE_APP_SOURCES ${WAYGUIDE_APP_GLOB})
list(REMOVE_DUPLICATES WAYGUIDE_APP_SOURCES)
list(REMOVE_ITEM WAYGUIDE_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
foreach(ext IN ITEMS mpc planners estimators)
  if(NOT TARGET wayguide_${ext})
    foreach(file IN LISTS WAYGUIDE_CLI_NEEDS_${ext})
      list(REMOVE_ITEM WAYGUIDE_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    endforeach()
  endif()
endforeach()
add_library(wayguide_cli ${WAYGUIDE_APP_SOURCES})
target_include_directories(wayguide_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/cli)
target_link_libraries(wayguide_cli PUBLIC wayguide_app CLI11::CLI11 Threads::Threads)
target_compile_options(wayguide_cli PRIVATE ${WAYGUIDE_WARNINGS})
# Only the file that finds the helper scripts knows the source tree's path, so nothing else is
# rebuilt (or cached apart) for a checkout at another place.
set_source_files_properties(src/cli/helper_scripts.cpp PROPERTIES
  COMPILE_DEFINITIONS WAYGUIDE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
wayguide_plugin_list(wayguide_cli FUNCTION wayguide_cli_commands
  REGISTRY ::wayguide::cli::Commands MACRO WAYGUIDE_COMMAND
  INCLUDE commands.hpp SOURCES ${WAYGUIDE_APP_SOURCES})
wayguide_plugin_list(wayguide_cli FUNCTION wayguide_cli_scenario_steps
  REGISTRY ::wayguide::cli::ScenarioSteps MACRO WAYGUIDE_SCENARIO_STEP
  INCLUDE commands.hpp SOURCES ${WAYGUIDE_APP_SOURCES})
wayguide_write_call_list(${WAYGUIDE_GENERATED}/wayguide_optional_guidance_laws.cpp
  FUNCTION wayguide_optional_guidance_laws REGISTRY ::wayguide::scenario::GuidanceRegistry
  INCLUDE wayguide/scenario/guidance_registry.hpp PROPERTY WAYGUIDE_GUIDANCE_LAW_LISTS)
target_sources(wayguide_cli PRIVATE ${WAYGUIDE_GENERATED}/wayguide_optional_guidance_laws.cpp)
# Only for the tests and the Python bindings, which have parts for each optional target; the
# command's own code never asks.
foreach(ext IN ITEMS mpc planners estimators)
  string(TOUPPER ${ext} ext_upper)
  if(TARGET wayguide_${ext})
    target_link_libraries(wayguide_cli PUBLIC wayguide_${ext})
    target_compile_definitions(wayguide_cli PUBLIC WAYGUIDE_HAS_${ext_upper}=1)
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/cmd_campaign.cpp)
  target_compile_definitions(wayguide_cli PUBLIC WAYGUIDE_HAS_CAMPAIGN=1)
endif()

add_executable(wayguide src/cli/main.cpp)
target_link_libraries(wayguide PRIVATE wayguide_cli)
target_compile_options(wayguide PRIVATE ${WAYGUIDE_WARNINGS})

# ---- bash completion and man page, generated from the built command's own options -----------
# (the man page by help2man, when it is installed).
find_program(WAYGUIDE_HELP2MAN help2man)
set(WAYGUIDE_SHARE_BUILD ${CMAKE_CURRENT_BINARY_DIR}/share)
set(WAYGUIDE_DOC_OUTPUTS ${WAYGUIDE_SHARE_BUILD}/bash-completion/completions/wayguide)
if(WAYGUIDE_HELP2MAN)
  list(APPEND WAYGUIDE_DOC_OUTPUTS ${WAYGUIDE_SHARE_BUILD}/man/man1/wayguide.1)
else()
  message(STATUS "wayguide: no man page (install help2man)")
endif()
add_custom_command(OUTPUT ${WAYGUIDE_DOC_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -DWAYGUIDE=$<TARGET_FILE:wayguide> -DOUT_DIR=${WAYGUIDE_SHARE_BUILD}
    -DHELP2MAN=${WAYGUIDE_HELP2MAN} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_docs.cmake
  DEPENDS wayguide ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_docs.cmake
  COMMENT "wayguide: bash completion and man page" VERBATIM)
add_custom_target(wayguide_docs ALL DEPENDS ${WAYGUIDE_DOC_OUTPUTS})

# ---- install: the libraries, their headers, the command, its helper scripts, a package config --
install(TARGETS wayguide_core wayguide_config wayguide_scenario wayguide_app wayguide_io
  EXPORT wayguideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/wayguide DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${WAYGUIDE_GENERATED}/include/wayguide/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wayguide)
foreach(ext IN ITEMS mpc planners estimators)
  string(TOUPPER ${ext} ext_upper)
  set(WAYGUIDE_EXPORT_${ext_upper} FALSE)
  if(TARGET wayguide_${ext})
    set(WAYGUIDE_EXPORT_${ext_upper} TRUE)
    set_target_properties(wayguide_${ext} PROPERTIES EXPORT_NAME ${ext})
    target_include_directories(wayguide_${ext} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(TARGETS wayguide_${ext} EXPORT wayguideTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${ext}/include/wayguide DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(TARGETS wayguide RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${WAYGUIDE_SHARE_BUILD}/bash-completion/completions/wayguide
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
if(WAYGUIDE_HELP2MAN)
  install(FILES ${WAYGUIDE_SHARE_BUILD}/man/man1/wayguide.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
# The binary finds these as ../share/wayguide/tools beside itself (cli::helper_script).
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wayguide/tools
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/wayguide)
install(FILES LICENSE CITATION.cff CHANGELOG.md README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

include(CMakePackageConfigHelpers)
set(WAYGUIDE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wayguide)
install(EXPORT wayguideTargets NAMESPACE wayguide:: DESTINATION ${WAYGUIDE_CMAKE_DIR})
configure_package_config_file(cmake/wayguideConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wayguideConfig.cmake INSTALL_DESTINATION ${WAYGUIDE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wayguideConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wayguideConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wayguideConfigVersion.cmake DESTINATION ${WAYGUIDE_CMAKE_DIR})

if(WAYGUIDE_PYTHON)
  # The extension links the static libraries, so they are compiled position-independent (the
  # executables are not; the golden test shows that -fPIC leaves the paper's flights bit-identical).
  foreach(lib IN ITEMS core config scenario app cli mpc planners_algorithms planners estimators)
    if(TARGET wayguide_${lib})
      set_target_properties(wayguide_${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
  endforeach()
endif()

if(WAYGUIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WAYGUIDE_PYTHON)
  add_subdirectory(python)
endif()
if(WAYGUIDE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(WAYGUIDE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
