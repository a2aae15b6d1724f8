find_package(GTest REQUIRED)
include(GoogleTest)

# Every test program: its own code compiled at -O1 in the optimised builds, and the headers that
# nearly all its files include precompiled once. The tests' time is spent in the libraries, which
# keep the build's optimisation; the tests' files (GoogleTest macros over many cases) were half
# of the build at -O3 and took 1.5–2x longer to compile than at -O1.
function(wayguide_test_program target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-O1>)
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Dense> <yaml-cpp/yaml.h>
    <cmath> <filesystem> <fstream> <sstream> <string> <vector>)
endfunction()

# The core's tests and those of the config, scenario and app layers: one folder per library.
file(GLOB WAYGUIDE_CORE_TESTS CONFIGURE_DEPENDS core/*.cpp config/*.cpp scenario/*.cpp app/*.cpp)
add_executable(wayguide_tests ${WAYGUIDE_CORE_TESTS})
wayguide_test_program(wayguide_tests)
target_link_libraries(wayguide_tests PRIVATE wayguide_cli GTest::gtest_main)
target_include_directories(wayguide_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wayguide_tests PRIVATE
  WAYGUIDE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WAYGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WAYGUIDE_BINARY="$<TARGET_FILE:wayguide>")
add_dependencies(wayguide_tests wayguide)
gtest_discover_tests(wayguide_tests DISCOVERY_TIMEOUT 60)

# Each optional target brings its own tests.
foreach(part IN ITEMS mpc planners estimators campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if(part STREQUAL "campaign" OR TARGET wayguide_${part})
      add_subdirectory(${part})
    endif()
  endif()
endforeach()

# The installed tree: find_package(wayguide) from a project outside, --version, the helper scripts.
# Not in the sanitizer build, whose static libraries only link into instrumented programs.
if(NOT WAYGUIDE_SANITIZE)
add_test(NAME Install.ConsumerBuildsAgainstInstalledWayguide
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.ConsumerBuildsAgainstInstalledWayguide PROPERTIES TIMEOUT 300)
endif()

# report.html in headless Chromium: no console error, every plot drawn (a screenshot's pixels).
# Skipped (exit 77, saying why) only where /usr/bin/chromium is absent; scripts/setup.sh
# installs it.
if(EXISTS /usr/bin/python3)
  add_test(NAME Report.HtmlDrawsEveryPlotInHeadlessChromium
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/report_html_test.py
      $<TARGET_FILE:wayguide> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_html_test)
  # Labelled `external`: its subject is a program outside wayguide (the browser), so the
  # sanitizer pass of .ci/run leaves it out; the `run` it starts is sanitized in many others.
  set_tests_properties(Report.HtmlDrawsEveryPlotInHeadlessChromium PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 1200 LABELS external)
endif()

# The result files as a user's script reads them (pandas, numpy), the manifests, exit codes,
# `run --set`, the bash completion and the man page: tests/files, with Debian's interpreter.
find_program(WAYGUIDE_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(WAYGUIDE_TEST_PYTHON AND NOT WAYGUIDE_SANITIZE)
  add_test(NAME Files.ResultFilesAndCommandLine
    COMMAND ${WAYGUIDE_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/files)
  set_tests_properties(Files.ResultFilesAndCommandLine PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;WAYGUIDE_BINARY=$<TARGET_FILE:wayguide>;WAYGUIDE_SOURCE_DIR=${PROJECT_SOURCE_DIR};WAYGUIDE_SHARE=${PROJECT_BINARY_DIR}/share"
    TIMEOUT 300)
endif()
