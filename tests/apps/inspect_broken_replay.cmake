# Copies the tiny replay, breaks one line of rgb.txt, and checks that
# `wayword inspect` exits with 1 and names the file and line.
file(REMOVE_RECURSE ${WORK})
file(COPY ${SOURCE}/ DESTINATION ${WORK})
file(READ ${WORK}/rgb.txt text)
string(REPLACE "1305031102.375304 rgb/1305031102.375304.png" "1305031102.375304" text "${text}")
file(WRITE ${WORK}/rgb.txt "${text}")
execute_process(COMMAND ${WAYWORD} inspect ${WORK}
  RESULT_VARIABLE status ERROR_VARIABLE message OUTPUT_QUIET)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got '${status}'")
endif()
if(NOT message MATCHES "rgb.txt:5: expected 2 fields")
  message(FATAL_ERROR "message does not name file and line: ${message}")
endif()
file(REMOVE_RECURSE ${WORK})
