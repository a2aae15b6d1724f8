# The `wayguide` Python package: build/python/wayguide/ holds the extension (_wayguide) and the
# pure-Python modules, so `PYTHONPATH=build/python` imports it from a build tree;
# `cmake --install` puts the same folder under the interpreter's site-packages of the prefix.
set(WAYGUIDE_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/wayguide)

pybind11_add_module(_wayguide src/module.cpp src/python_guidance.cpp src/yaml_bridge.cpp)
target_link_libraries(_wayguide PRIVATE wayguide_cli)
# The paper's scenario text, generated for src/scenario (Scenario.set() on the built-in scenario).
target_include_directories(_wayguide PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_options(_wayguide PRIVATE ${WAYGUIDE_WARNINGS})
set_target_properties(_wayguide PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${WAYGUIDE_PYTHON_PACKAGE_DIR})

file(GLOB WAYGUIDE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wayguide/*.py)
foreach(source IN LISTS WAYGUIDE_PYTHON_SOURCES)
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${WAYGUIDE_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# The distribution's metadata, so that importlib.metadata.version("wayguide") answers from a build
# tree (PYTHONPATH=build/python) and from an installed prefix alike.
set(WAYGUIDE_DIST_INFO wayguide-${PROJECT_VERSION}.dist-info)
file(WRITE ${PROJECT_BINARY_DIR}/python/${WAYGUIDE_DIST_INFO}/METADATA
  "Metadata-Version: 2.1\nName: wayguide\nVersion: ${PROJECT_VERSION}\n"
  "Summary: Robust waypoint guidance of multirotors: simulate, compare, identify, plan\n"
  "License: see LICENSE\nRequires-Dist: numpy\n")
file(WRITE ${PROJECT_BINARY_DIR}/python/${WAYGUIDE_DIST_INFO}/INSTALLER "cmake\n")

# lib/pythonX.Y/site-packages, or dist-packages for a Debian interpreter (which reads
# /usr/local/lib/pythonX.Y/dist-packages).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sys; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'))"
  OUTPUT_VARIABLE WAYGUIDE_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(WAYGUIDE_PYTHON_INSTALL_DIR "${WAYGUIDE_PYTHON_SITE}" CACHE STRING
  "Where `cmake --install` puts the wayguide Python package, relative to the prefix")
install(TARGETS _wayguide LIBRARY DESTINATION ${WAYGUIDE_PYTHON_INSTALL_DIR}/wayguide)
install(FILES ${WAYGUIDE_PYTHON_SOURCES} DESTINATION ${WAYGUIDE_PYTHON_INSTALL_DIR}/wayguide)
install(DIRECTORY ${PROJECT_BINARY_DIR}/python/${WAYGUIDE_DIST_INFO}
  DESTINATION ${WAYGUIDE_PYTHON_INSTALL_DIR})

if(WAYGUIDE_BUILD_TESTS)
  # The pytest suite (python/tests) and the examples, run by ctest with Debian's interpreter.
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;WAYGUIDE_BINARY=$<TARGET_FILE:wayguide>;WAYGUIDE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endif()
