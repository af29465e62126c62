# Runs the application, checks its output against EXPECT (a regular expression), then checks
# what the picture it wrote shows with bsr_png_check (tests/support/png_check.cpp): a test
# that only checked a file exists could not fail on a black or blank picture.
#   -DARGS=a|b|c (the command, '|' between arguments) -DOUT=png -DCHECK=bsr_png_check
#   -DCHECK_ARGS=x|y -DEXPECT=regex
string(REPLACE "|" ";" args "${ARGS}")
string(REPLACE "|" ";" check_args "${CHECK_ARGS}")
file(REMOVE "${OUT}")
execute_process(COMMAND ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the command failed (${rc}):\n${out}\n${err}")
endif()
if(EXPECT AND NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "the output does not match '${EXPECT}':\n${out}\n${err}")
endif()
execute_process(COMMAND "${CHECK}" "${OUT}" ${check_args} RESULT_VARIABLE crc
                OUTPUT_VARIABLE cout ERROR_VARIABLE cerr)
message("${out}${cout}${cerr}")
if(NOT crc EQUAL 0)
  message(FATAL_ERROR "the picture does not show what it should (bsr_png_check ${crc})")
endif()
