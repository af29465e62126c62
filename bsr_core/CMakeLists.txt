# bsr_core: the Buffered Surface Rendering pipeline. C++20, GLM and OpenMP only.
add_library(bsr_core
  src/volume.cpp
  src/substance.cpp
  src/view.cpp
  src/clip_polygon.cpp
  src/normal_codec.cpp
  src/gradient.cpp
  src/view_transform.cpp
  src/footprint_table.cpp
  src/surface_stage.cpp
  src/interior_means.cpp
  src/surface_curvature.cpp
  src/sheet_normal.cpp
  src/surface_voxels.cpp
  src/box_offset.cpp
  src/projection_stage.cpp
  src/splat_stage.cpp
  src/trim_refill.cpp
  src/shading_stage.cpp
  src/clip_raster.cpp
  src/compositing_stage.cpp
  src/cut_stage.cpp
  src/renderer.cpp
  src/threshold.cpp
  src/threading.cpp
)
add_library(bsr::core ALIAS bsr_core)
target_include_directories(bsr_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_core PUBLIC glm::glm PRIVATE OpenMP::OpenMP_CXX bsr_warnings)
# OpenMP's passive wait policy for the programs that ask for it: bsr_passive_openmp(TARGET)
# builds TARGET as TARGET-real and, under TARGET's own name, a launcher that sets
# OMP_WAIT_POLICY=passive (unless the user set it) and executes TARGET-real
# (launcher/passive_openmp_launcher.cpp says why). $<TARGET_FILE:TARGET> is the real program.
function(bsr_passive_openmp target)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME "${target}-real")
  add_executable(${target}_launcher ${PROJECT_SOURCE_DIR}/bsr_core/launcher/passive_openmp_launcher.cpp)
  set_target_properties(${target}_launcher PROPERTIES OUTPUT_NAME "${target}")
  target_compile_definitions(${target}_launcher PRIVATE BSR_REAL_PROGRAM="${target}-real")
  target_link_libraries(${target}_launcher PRIVATE bsr_warnings)
  add_dependencies(${target}_launcher ${target})
endfunction()
# Kernels call sqrt and floor on values known to be in range; errno is never read.
target_compile_options(bsr_core PRIVATE -fno-math-errno)
set_target_properties(bsr_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(BSR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bsr_core_bench bench/bsr_core_bench.cpp)
  target_link_libraries(bsr_core_bench PRIVATE bsr_core bsr_phantom benchmark::benchmark bsr_warnings)
  bsr_passive_openmp(bsr_core_bench)
endif()
