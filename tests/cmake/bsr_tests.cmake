# How this suite registers a test that needs something the machine may lack: it runs through
# `sh`, exits 77 when the thing is absent, and CTest reports it as skipped (SKIP_RETURN_CODE),
# never as passed and never silently missing.
#
#   bsr_test(NAME name LABELS l... NEEDS path-or-program... COMMAND cmd args...
#            [PASS_REGULAR_EXPRESSION re] [TIMEOUT s] [WORKING_DIRECTORY dir] [WILL_FAIL])
#
# WILL_FAIL: a known failure, measured and not loosened, that CTest reports passed while it
# fails and failed once it passes (so that it is taken off).
#
# Every test of the suite is registered here (bsr_test, or bsr_picture_test below) or by
# gtest_discover_tests. An argument may not hold a semicolon (CMake would split it): a
# regular expression matches one with a dot.
#
# NEEDS entries that are absolute paths must exist; others are programs on PATH. GoogleTest
# suites go through gtest_discover_tests, which marks "[  SKIPPED ]" as skipped itself.
function(bsr_test)
  cmake_parse_arguments(T "WILL_FAIL" "NAME;PASS_REGULAR_EXPRESSION;TIMEOUT;WORKING_DIRECTORY"
                        "LABELS;NEEDS;COMMAND" ${ARGN})
  set(checks "")
  foreach(need ${T_NEEDS})
    if(IS_ABSOLUTE "${need}")
      string(APPEND checks "test -e '${need}' || { echo 'skipped: no ${need}'; exit 77; }; ")
    else()
      string(APPEND checks "command -v '${need}' >/dev/null || { echo 'skipped: no ${need}'; exit 77; }; ")
    endif()
  endforeach()
  set(quoted "")
  foreach(arg ${T_COMMAND})
    # Single-quoted for sh, a quote inside closed, escaped and reopened.
    string(REPLACE "'" "'\\''" arg "${arg}")
    string(APPEND quoted " '${arg}'")
  endforeach()
  if(T_WORKING_DIRECTORY)
    add_test(NAME ${T_NAME} COMMAND sh -c "${checks}exec${quoted}"
             WORKING_DIRECTORY "${T_WORKING_DIRECTORY}")
  else()
    add_test(NAME ${T_NAME} COMMAND sh -c "${checks}exec${quoted}")
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" SKIP_RETURN_CODE 77)
  if(T_PASS_REGULAR_EXPRESSION)
    set_tests_properties(${T_NAME} PROPERTIES PASS_REGULAR_EXPRESSION "${T_PASS_REGULAR_EXPRESSION}")
  endif()
  if(T_TIMEOUT)
    set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
  if(T_WILL_FAIL)
    set_tests_properties(${T_NAME} PROPERTIES WILL_FAIL TRUE)
  endif()
endfunction()

# A picture test: runs a program that writes a PNG, matches its output against EXPECT, then
# checks what the picture shows with bsr_png_check (tests/app/run_and_check_png.cmake says
# why). COMMAND and CHECK_ARGS are lists; OUT is the PNG the command writes.
#
#   bsr_picture_test(NAME name LABELS l... OUT png COMMAND cmd args... CHECK_ARGS a...
#                    EXPECT re [TIMEOUT s])
function(bsr_picture_test)
  cmake_parse_arguments(P "" "NAME;OUT;EXPECT;TIMEOUT" "LABELS;COMMAND;CHECK_ARGS" ${ARGN})
  string(REPLACE ";" "|" command "${P_COMMAND}")
  string(REPLACE ";" "|" check_args "${P_CHECK_ARGS}")
  set(timeout "")
  if(P_TIMEOUT)
    set(timeout TIMEOUT ${P_TIMEOUT})
  endif()
  bsr_test(NAME ${P_NAME} LABELS ${P_LABELS}
           COMMAND ${CMAKE_COMMAND} -DOUT=${P_OUT} "-DARGS=${command}"
                   -DCHECK=$<TARGET_FILE:bsr_png_check> "-DCHECK_ARGS=${check_args}"
                   "-DEXPECT=${P_EXPECT}"
                   -P ${PROJECT_SOURCE_DIR}/tests/app/run_and_check_png.cmake
           ${timeout})
endfunction()
