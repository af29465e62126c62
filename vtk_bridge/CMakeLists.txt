# vtk_bridge: what speaks VTK rendering: frames as vtkImageData, PNG output, the VTK views,
# widgets, the tracker bridge. The readers are io/ (bsr_io), which this links.

add_library(bsr_vtk_bridge
  src/frame_image.cpp
  src/vtk_view.cpp
  src/clip_cap.cpp
  src/label_surfaces.cpp
  src/side_by_side.cpp
  src/camera_sync.cpp
  src/plane_slice.cpp
  src/model_loader.cpp
  src/tracker_bridge.cpp
  src/image_metrics.cpp
  src/offscreen_window.cpp
  vtkext/vtkBSRImageActor.cxx
  vtkext/vtkBSRPlaneWidget.cxx
  vtkext/vtkBSRInteractorStyle.cxx
)
add_library(bsr::vtk_bridge ALIAS bsr_vtk_bridge)
# OpenCV's core and imgproc for image metrics (Debian ships no CMake package for them alone).
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)

# Xlib, to hold one X display connection for the process (bsr_vtk/offscreen_window.hpp).
find_package(X11 REQUIRED)

# VTK subclasses live in vtkext/, named as VTK names its classes.
target_include_directories(bsr_vtk_bridge PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/vtkext>)
target_include_directories(bsr_vtk_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_vtk_bridge PUBLIC bsr_core bsr_io bsr_tracking ${VTK_LIBRARIES} PRIVATE ${OPENCV_CORE_LIBRARY} ${OPENCV_IMGPROC_LIBRARY} X11::X11 bsr_warnings)
target_include_directories(bsr_vtk_bridge SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
vtk_module_autoinit(TARGETS bsr_vtk_bridge MODULES ${VTK_LIBRARIES})

if(BSR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bsr_io_bench bench/bsr_io_bench.cpp)
  target_compile_definitions(bsr_io_bench PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}")
  target_link_libraries(bsr_io_bench PRIVATE bsr_vtk_bridge benchmark::benchmark bsr_warnings)
endif()
