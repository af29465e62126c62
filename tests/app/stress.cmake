# `bsr-bench stress` in CTest. The command exits non-zero on any FAIL; every case must pass
# its bound (none is a known failure: the anisotropic normal-error cases at z/x 5 and 8 pass
# since the ramp fit counts a third material's samples as a plateau, bsr_core/src/
# surface_stage.cpp), none may be skipped, the CSV must hold every printed line, and the exit
# status must agree with the lines.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" stress --out-dir "${OUT}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT EXISTS "${OUT}/stress.csv")
  message(FATAL_ERROR "stress wrote no stress.csv (${rc}): ${err}")
endif()
# A CMake list splits at ';': make the case names' semicolons commas first.
string(REPLACE ";" "," lines "${out}")
string(REPLACE "\n" ";" lines "${lines}")
set(passes 0)
set(infos 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^FAIL  ")
    message(FATAL_ERROR "stress: a case failed: ${line}")
  elseif(line MATCHES "^PASS  (.*[^ ]) +[-0-9.e+]+  \\(")
    math(EXPR passes "${passes} + 1")
  elseif(line MATCHES "^INFO  ")
    math(EXPR infos "${infos} + 1")  # figures that explain others, without a bound
  elseif(line MATCHES "^SKIP")
    message(FATAL_ERROR "stress: the full run skipped a case: ${line}")
  endif()
endforeach()
# 37 cases when this list was made (seven groups).
set(total ${passes})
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
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stress exited ${rc} although every case passed: ${err}")
endif()
message(STATUS "stress: ${passes} cases pass")
