cmake_minimum_required(VERSION 3.20)
project(wayguide VERSION 0.1.0 LANGUAGES CXX)

# ---- options --------------------------------------------------------------------------------
option(WAYGUIDE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WAYGUIDE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(WAYGUIDE_WITH_MPC "Build the Ipopt MPC guidance (mpc/)" ON)
option(WAYGUIDE_WITH_PLANNERS "Build the OMPL waypoint planners (planners/)" ON)
option(WAYGUIDE_WITH_ESTIMATORS "Build the Ceres closed-loop identification (estimators/)" ON)
option(WAYGUIDE_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(WAYGUIDE_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(WAYGUIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(WAYGUIDE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# ---- the core: math → vehicle → control → guidance → sim. Eigen only. -----------------------
add_library(wayguide_core
  src/math/rotation.cpp
  src/vehicle/params.cpp
  src/vehicle/mixer.cpp
  src/vehicle/plant.cpp
  src/control/inner_loop.cpp
  src/guidance/reduced_model.cpp
  src/guidance/reference_filter.cpp
  src/guidance/waypoint_supervisor.cpp
  src/guidance/agsmc.cpp
  src/guidance/unsupervised.cpp
  src/sim/disturbance.cpp
  src/sim/environment.cpp
  src/sim/metrics.cpp
  src/sim/simulator.cpp
)
add_library(wayguide::core ALIAS wayguide_core)
target_include_directories(wayguide_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayguide_core PUBLIC Eigen3::Eigen)
target_compile_options(wayguide_core PRIVATE ${WAYGUIDE_WARNINGS})

# ---- io: configuration files and result files (yaml-cpp, nlohmann_json, fmt) -----------------
add_library(wayguide_io
  src/io/yaml_util.cpp
  src/io/scenario.cpp
  src/io/atomic_file.cpp
  src/io/results.cpp
  src/io/guidance_registry.cpp
  src/io/run.cpp
)
add_library(wayguide::io ALIAS wayguide_io)
target_link_libraries(wayguide_io PUBLIC wayguide_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(wayguide_io PRIVATE ${WAYGUIDE_WARNINGS})
target_compile_definitions(wayguide_io PUBLIC
  WAYGUIDE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# ---- targets that each confine one heavy dependency ------------------------------------------
set(WAYGUIDE_EXTENSION_LIBS "")
if(WAYGUIDE_WITH_MPC AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpc/CMakeLists.txt)
  add_subdirectory(mpc)
endif()
if(WAYGUIDE_WITH_PLANNERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planners/CMakeLists.txt)
  add_subdirectory(planners)
endif()
if(WAYGUIDE_WITH_ESTIMATORS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimators/CMakeLists.txt)
  add_subdirectory(estimators)
endif()

# ---- the `wayguide` command ------------------------------------------------------------------
file(GLOB WAYGUIDE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(wayguide ${WAYGUIDE_CLI_SOURCES})
target_link_libraries(wayguide PRIVATE wayguide_io CLI11::CLI11 Threads::Threads ${WAYGUIDE_EXTENSION_LIBS})
target_compile_options(wayguide PRIVATE ${WAYGUIDE_WARNINGS})
foreach(ext IN ITEMS MPC PLANNERS ESTIMATORS)
  string(TOLOWER ${ext} ext_lower)
  if(TARGET wayguide_${ext_lower})
    target_compile_definitions(wayguide PRIVATE WAYGUIDE_HAS_${ext}=1)
  endif()
endforeach()

if(WAYGUIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WAYGUIDE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
