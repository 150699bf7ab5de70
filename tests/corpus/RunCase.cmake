# One bad input through one executable (tests/CMakeLists.txt, lasergrasp_corpus_case): it must
# end by itself within 10 s (no signal, no hang) and say what is wrong, naming the input.
# -DCOMMAND=exe|arg|... (| separates the arguments: ctest splits its own at semicolons),
# -DNAME=the input's file name.
string(REPLACE "|" ";" command "${COMMAND}")
execute_process(COMMAND ${command} TIMEOUT 10 RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "${NAME}: the program did not end by itself: ${rc}\n${err}")
endif()
if(rc GREATER 127)
    message(FATAL_ERROR "${NAME}: killed by a signal (exit ${rc})\n${err}")
endif()
# The CLI announces the source it opened ("source: NAME, 4 frames"): that line names the input
# and says nothing about what is wrong with it, so it does not count.
string(REGEX REPLACE "\nsource: [^\n]*" "" output "\n${out}${err}")
string(FIND "${output}" "${NAME}" named)
if(named EQUAL -1)
    message(FATAL_ERROR "${NAME}: exit ${rc} with no message naming it\n${err}")
endif()
string(REGEX MATCH "[^\n]*${NAME}[^\n]*" said "${output}")
message(STATUS "exit ${rc}: ${said}")
