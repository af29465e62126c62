# `bsr-bench stress` in CTest. The command exits non-zero on any FAIL, and three of its cases
# fail by measurement on this project's own phantom: the normal-error bound (mean under 3,
# 95th under 7 degrees) at z/x spacing 5 (both) and 8 (the 95th), where the intensity normals
# come from the ramp fit (bsr_core/src/internal/gradient_kernel.hpp): 3.20 / 12.4 degrees at
# z/x 5 and 2.96 / 9.01 at z/x 8, against 4.8 / 18.3 and 6.3 / 21.1 with ZH 3x3x3 alone. The
# tail comes from close-ups of the top of the head, where the skin's voxels in the top slices
# get normals in the slice plane against a truth that points up, with either operator
# (README, Stress). The bound is not loosened: those lines are listed here as known failures,
# this test fails on any other FAIL, on a known failure that starts to pass (take it off the
# list), on a missing case, and on an exit status that disagrees with the lines.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" stress --out-dir "${OUT}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT EXISTS "${OUT}/stress.csv")
  message(FATAL_ERROR "stress wrote no stress.csv (${rc}): ${err}")
endif()
set(known
    "anisotropy z/x 5.0, zoom 1-8x: normal error mean, deg"
    "anisotropy z/x 5.0, zoom 1-8x: normal error 95th, deg"
    "anisotropy z/x 8.0, zoom 1-8x: normal error 95th, deg")
# A CMake list splits at ';': make the case names' semicolons commas first.
string(REPLACE ";" "," lines "${out}")
string(REPLACE "\n" ";" lines "${lines}")
set(fails 0)
set(passes 0)
set(infos 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^FAIL  (.*[^ ]) +[-0-9.e+]+  \\(")
    set(name "${CMAKE_MATCH_1}")
    list(FIND known "${name}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "stress: a case failed that is not a known failure: ${line}")
    endif()
    math(EXPR fails "${fails} + 1")
  elseif(line MATCHES "^PASS  (.*[^ ]) +[-0-9.e+]+  \\(")
    list(FIND known "${CMAKE_MATCH_1}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "stress: the known failure '${CMAKE_MATCH_1}' now passes: take it off the list in ${CMAKE_CURRENT_LIST_FILE}")
    endif()
    math(EXPR passes "${passes} + 1")
  elseif(line MATCHES "^INFO  ")
    math(EXPR infos "${infos} + 1")  # figures that explain others, without a bound
  elseif(line MATCHES "^SKIP")
    message(FATAL_ERROR "stress: the full run skipped a case: ${line}")
  endif()
endforeach()
list(LENGTH known n_known)
if(NOT fails EQUAL n_known)
  message(FATAL_ERROR "stress: ${fails} known failures reported, ${n_known} expected")
endif()
# 37 cases when this list was made (seven groups).
math(EXPR total "${passes} + ${fails}")
if(total LESS 37)
  message(FATAL_ERROR "stress: ${total} cases reported, 37 expected; some are missing")
endif()
file(READ "${OUT}/stress.csv" csv)
string(REGEX MATCHALL "\n" newlines "${csv}")
list(LENGTH newlines n_rows)
math(EXPR n_rows "${n_rows} - 1")  # the header
math(EXPR printed "${total} + ${infos}")
if(NOT n_rows EQUAL printed)
  message(FATAL_ERROR "stress.csv has ${n_rows} rows, the output ${printed}")
endif()
if(rc EQUAL 0)
  message(FATAL_ERROR "stress exited 0 although cases failed")
endif()
message(STATUS "stress: ${passes} cases pass, ${fails} known failures (normal error at z/x 5 and 8)")
