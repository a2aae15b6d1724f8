# libFuzzer harnesses, one per reader. Built only with -DWAYGUIDE_FUZZ=ON and clang;
# scripts/fuzz.sh configures build-fuzz with the instrumentation flags for the whole tree
# (-fsanitize=fuzzer-no-link,address,undefined) and runs each target over its corpus/<reader>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WAYGUIDE_FUZZ needs clang (libFuzzer); configure with CXX=clang++-14")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "the libraries are not built with -fsanitize=fuzzer-no-link: the fuzzers will "
                  "not see their coverage. Use scripts/fuzz.sh.")
endif()

set(WAYGUIDE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

function(wayguide_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${WAYGUIDE_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${WAYGUIDE_FUZZ_FLAGS})
  target_compile_definitions(${name} PRIVATE WAYGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_property(GLOBAL APPEND PROPERTY WAYGUIDE_FUZZ_TARGETS ${name})
endfunction()

# config, scenario and app readers.
wayguide_fuzz_target(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE wayguide_scenario)
wayguide_fuzz_target(fuzz_model_file fuzz_model_file.cpp)
target_link_libraries(fuzz_model_file PRIVATE wayguide_scenario)
if(EXISTS ${PROJECT_SOURCE_DIR}/src/app/campaign.cpp)
  wayguide_fuzz_target(fuzz_campaign fuzz_campaign.cpp)
  target_link_libraries(fuzz_campaign PRIVATE wayguide_cli)
endif()

# The log and mission readers are compiled in from their sources, so that fuzzing them needs
# neither Ceres nor OMPL (these files use neither) and works whatever WAYGUIDE_WITH_* say.
set(est ${PROJECT_SOURCE_DIR}/estimators)
if(EXISTS ${est}/src/ulog.cpp AND EXISTS ${est}/src/log_readers.cpp)
  set(readers ${est}/src/ulog.cpp ${est}/src/ulog_record.cpp ${est}/src/log_readers.cpp
              ${est}/src/column_mapping.cpp)
  add_library(wayguide_fuzz_log_readers STATIC
    ${readers} ${est}/src/log_formats.cpp ${est}/src/flight_record.cpp)
  target_include_directories(wayguide_fuzz_log_readers PUBLIC ${est}/include)
  # The readers register their formats (WAYGUIDE_LOG_FORMAT), as in wayguide_estimators.
  wayguide_plugin_list(wayguide_fuzz_log_readers FUNCTION wayguide_estimators_log_formats
    REGISTRY ::wayguide::estimators::LogFormatRegistry MACRO WAYGUIDE_LOG_FORMAT
    INCLUDE wayguide/estimators/log_formats.hpp SOURCES ${readers})
  target_link_libraries(wayguide_fuzz_log_readers PUBLIC wayguide_core yaml-cpp)
  foreach(t IN ITEMS ulog delimited_log column_mapping)
    wayguide_fuzz_target(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE wayguide_fuzz_log_readers)
  endforeach()
endif()
set(scenario_src ${PROJECT_SOURCE_DIR}/src/scenario)
if(EXISTS ${scenario_src}/mission_file.cpp)
  wayguide_fuzz_target(fuzz_mission fuzz_mission.cpp ${scenario_src}/mission_file.cpp
    ${scenario_src}/mission_items.cpp ${scenario_src}/mission_writers.cpp)
  target_include_directories(fuzz_mission PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(fuzz_mission PRIVATE wayguide_core wayguide_config nlohmann_json::nlohmann_json
    fmt::fmt)
endif()

# The list scripts/fuzz.sh runs: one target name a line.
get_property(targets GLOBAL PROPERTY WAYGUIDE_FUZZ_TARGETS)
string(REPLACE ";" "\n" targets_text "${targets}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${targets_text}\n")
add_custom_target(fuzz_all DEPENDS ${targets})
