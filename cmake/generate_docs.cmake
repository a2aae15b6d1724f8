# Writes the bash completion and, where help2man is found, the man page of the built `wayguide`,
# both from the command itself, so that they name every subcommand and option it has.
#   cmake -DWAYGUIDE=path/to/wayguide -DOUT_DIR=... [-DHELP2MAN=path] -P generate_docs.cmake
file(MAKE_DIRECTORY ${OUT_DIR}/bash-completion/completions ${OUT_DIR}/man/man1)
execute_process(COMMAND ${WAYGUIDE} --bash-completion
  OUTPUT_FILE ${OUT_DIR}/bash-completion/completions/wayguide RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "wayguide --bash-completion failed (${rc})")
endif()
if(NOT HELP2MAN)
  return()
endif()

# Each subcommand's --help as a section of the page ("Subcommands:" of the top-level help).
execute_process(COMMAND ${WAYGUIDE} --help OUTPUT_VARIABLE top)
string(REGEX REPLACE ".*\n[Ss][Uu][Bb][Cc][Oo][Mm][Mm][Aa][Nn][Dd][Ss]:\n" "" listing "${top}")
string(REGEX MATCHALL "(^|\n)  [a-z]+" names "${listing}")
set(include "[COMMANDS]\n")
foreach(entry IN LISTS names)
  string(STRIP "${entry}" name)
  execute_process(COMMAND ${WAYGUIDE} ${name} --help OUTPUT_VARIABLE help)
  string(REPLACE "\\" "\\e" help "${help}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
  string(APPEND include ".SS wayguide ${name}\n.nf\n${help}.fi\n")
endforeach()
string(APPEND include "[EXIT STATUS]\n0 done; 1 it ran but failed (a flight did not complete, a fit failed, a file "
  "could not be written); 2 a bad command line or bad input; 130, 143 stopped by SIGINT, SIGTERM.\n"
  "[FILES]\nThe result files and their columns: docs/files.md of the source tree.\n")
file(WRITE ${OUT_DIR}/man/wayguide.h2m "${include}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
  --name "waypoint guidance of multirotor aerial vehicles"
  --include ${OUT_DIR}/man/wayguide.h2m --output ${OUT_DIR}/man/man1/wayguide.1 ${WAYGUIDE}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed (${rc}): ${err}")
endif()
