cmake_minimum_required(VERSION 3.22)
# VTK 9.1's CMake package needs the C language enabled (it probes MPI's C API).
project(bsr_viewer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# All options in one place.
option(BSR_WITH_VTK "Build vtk_bridge and the bsr-viewer application (needs VTK 9)" ON)
option(BSR_WITH_APP "Build the rendering bridge and the application (OFF: the readers alone)" ON)
option(BSR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BSR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BSR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BSR_BUILD_FUZZERS "Build the libFuzzer targets (clang; see tests/fuzz/run.sh)" OFF)
set(BSR_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real test data (the frog, NRRD variants); tests that need it skip when absent")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

add_library(bsr_warnings INTERFACE)
target_compile_options(bsr_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion)

if(BSR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_subdirectory(bsr_core)
add_subdirectory(phantom)

if(BSR_WITH_VTK)
  # Debian's VTK 9.1 package requires MPI's C component to be found first.
  find_package(MPI COMPONENTS C)
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc CommonExecutionModel
               IOImage IOLegacy IOXML ImagingCore FiltersCore FiltersGeneral RenderingCore
               RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2 RenderingFreeType
               InteractionStyle InteractionWidgets RenderingAnnotation FiltersSources GUISupportQt ChartsCore
               ViewsContext2D RenderingContextOpenGL2)
endif()
# The input side first: the file gate is used by tracking and the application alike.
add_subdirectory(vtk_bridge/io)
add_subdirectory(tracking)

if(BSR_WITH_VTK AND BSR_WITH_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(vtk_bridge)
  add_subdirectory(tests/validation)
  add_subdirectory(app)
endif()

if(BSR_BUILD_FUZZERS AND BSR_WITH_VTK)
  add_subdirectory(tests/fuzz)
endif()

if(BSR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

message(STATUS "bsr-viewer ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}, VTK ${BSR_WITH_VTK}, "
               "tests ${BSR_BUILD_TESTS}, benchmarks ${BSR_BUILD_BENCHMARKS}, sanitizers ${BSR_SANITIZE}")
