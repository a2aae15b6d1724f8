# Writes build_info.cpp: the source tree's git commit (short and full, and whether tracked files
# differed from it), the build type, the compiler and the versions of the libraries the build was
# configured with. Rewritten only when its text changes, so a build recompiles one file at most.
# Run with -DSOURCE_DIR=... -DOUT=... -DBUILD_TYPE=... -DCOMPILER=... -DDEPENDENCIES=a=1,b=2
set(commit "unknown")
set(full "unknown")
set(dirty "false")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty
                  OUTPUT_VARIABLE described RESULT_VARIABLE rc ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND NOT described STREQUAL "")
    set(commit "${described}")
    if(described MATCHES "-dirty$")
      set(dirty "true")
    endif()
  endif()
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse HEAD
                  OUTPUT_VARIABLE head RESULT_VARIABLE rc ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND NOT head STREQUAL "")
    set(full "${head}")
  endif()
endif()

# A C++ string literal of `value` (quotes and backslashes escaped).
function(cxx_literal value out)
  string(REPLACE "\\" "\\\\" value "${value}")
  string(REPLACE "\"" "\\\"" value "${value}")
  set(${out} "\"${value}\"" PARENT_SCOPE)
endfunction()

set(entries "")
string(REPLACE "," ";" dependency_list "${DEPENDENCIES}")
foreach(entry IN LISTS dependency_list)
  string(FIND "${entry}" "=" at)
  if(at LESS 1)
    continue()
  endif()
  string(SUBSTRING "${entry}" 0 ${at} name)
  math(EXPR from "${at} + 1")
  string(SUBSTRING "${entry}" ${from} -1 version)
  if(version STREQUAL "")
    set(version "unknown")
  endif()
  cxx_literal("${name}" name)
  cxx_literal("${version}" version)
  string(APPEND entries "      {${name}, ${version}},\n")
endforeach()
cxx_literal("${commit}" commit)
cxx_literal("${full}" full)
cxx_literal("${BUILD_TYPE}" build_type)
cxx_literal("${COMPILER}" compiler)

set(text "#include \"wayguide/version.hpp\"

const char* wayguide::build_commit() { return ${commit}; }
const char* wayguide::build_commit_full() { return ${full}; }
bool wayguide::build_tree_dirty() { return ${dirty}; }
const char* wayguide::build_type() { return ${build_type}; }
const char* wayguide::build_compiler() { return ${compiler}; }
std::vector<std::pair<std::string, std::string>> wayguide::build_dependencies() {
  return {
${entries}  };
}
")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
