# libFuzzer targets, one per parser, all from fuzz_reader.cpp (configure with clang and
# -DBSR_BUILD_FUZZERS=ON; tests/fuzz/run.sh does). Each: target name | the file name the input
# is written as | the define that picks the parser.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BSR_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
set(BSR_FUZZ_TARGETS
  "fuzz_nrrd|input.seg.nrrd|BSR_FUZZ_VOLUME"
  "fuzz_nhdr|input.nhdr|BSR_FUZZ_VOLUME"
  "fuzz_vtk_legacy|input.vtk|BSR_FUZZ_VOLUME"
  "fuzz_nifti|input.nii|BSR_FUZZ_VOLUME"
  "fuzz_nifti_gz|input.nii.gz|BSR_FUZZ_VOLUME"
  "fuzz_metaimage|input.mha|BSR_FUZZ_VOLUME"
  "fuzz_vti|input.vti|BSR_FUZZ_VOLUME"
  "fuzz_session|session.json|BSR_FUZZ_SESSION"
  "fuzz_preset|preset.json|BSR_FUZZ_PRESET"
  "fuzz_aruco_config|aruco.json|BSR_FUZZ_ARUCO"
  "fuzz_pose_log|poses.csv|BSR_FUZZ_POSE_LOG"
  "fuzz_colour_table|colours.txt|BSR_FUZZ_COLOURS")
foreach(spec ${BSR_FUZZ_TARGETS})
  string(REPLACE "|" ";" entry "${spec}")
  list(GET entry 0 target)
  list(GET entry 1 file)
  list(GET entry 2 kind)
  add_executable(${target} fuzz_reader.cpp)
  target_compile_definitions(${target} PRIVATE ${kind} BSR_FUZZ_FILE="${file}")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  if(kind MATCHES "SESSION|PRESET|ARUCO")
    target_link_libraries(${target} PRIVATE bsr_documents)
  else()
    target_link_libraries(${target} PRIVATE bsr_io bsr_tracking)
  endif()
  list(APPEND BSR_FUZZ_NAMES ${target})
endforeach()
add_custom_target(fuzzers DEPENDS ${BSR_FUZZ_NAMES})
