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
  src/projection_stage.cpp
  src/splat_stage.cpp
  src/shading_stage.cpp
  src/clip_raster.cpp
  src/compositing_stage.cpp
  src/cut_stage.cpp
  src/renderer.cpp
  src/phantom.cpp
  src/threshold.cpp
)
add_library(bsr::core ALIAS bsr_core)
target_include_directories(bsr_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_core PUBLIC glm::glm PRIVATE OpenMP::OpenMP_CXX bsr_warnings)
# Kernels call sqrt and floor on values known to be in range; errno is never read.
target_compile_options(bsr_core PRIVATE -fno-math-errno)
set_target_properties(bsr_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(BSR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bsr_core_bench bench/bsr_core_bench.cpp)
  target_link_libraries(bsr_core_bench PRIVATE bsr_core benchmark::benchmark bsr_warnings)
endif()
