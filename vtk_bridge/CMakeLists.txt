# vtk_bridge: what speaks VTK rendering: frames as vtkImageData, PNG output, the VTK views,
# widgets, the tracker bridge. The readers are io/ (bsr_io), which this links.

add_library(bsr_vtk_bridge
  src/frame_image.cpp
  src/vtk_view.cpp
  src/clip_cap.cpp
  src/prism_cut.cpp
  src/normal_pass.cpp
  src/label_surfaces.cpp
  src/views/raycast_view.cpp
  src/views/surface_view.cpp
  src/side_by_side.cpp
  src/camera_sync.cpp
  src/plane_slice.cpp
  src/model_loader.cpp
  src/tracker_bridge.cpp
  src/offscreen_window.cpp
)
add_library(bsr::vtk_bridge ALIAS bsr_vtk_bridge)
# Xlib, to hold one X display connection for the process (bsr_vtk/offscreen_window.hpp).
find_package(X11 REQUIRED)

target_include_directories(bsr_vtk_bridge PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(bsr_vtk_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_vtk_bridge PUBLIC bsr_core bsr_io bsr_tracking ${VTK_LIBRARIES} PRIVATE BSR::vtkBSRVolume X11::X11 bsr_warnings)
vtk_module_autoinit(TARGETS bsr_vtk_bridge MODULES ${VTK_LIBRARIES})

# The VTK subclasses, named as VTK names its classes, are VTK modules of their own: BSR::vtkBSRExt
# (vtkext/: the image actor, the plane widget, the interactor style), which links this library,
# and BSR::vtkBSRVolume (vtkvolume/: the polygon-cut CPU ray cast), which this library links.
# (Nothing is installed; vtk_module_build still wants relative install destinations, which
# GNUInstallDirs gives.)
include(GNUInstallDirs)
vtk_module_scan(
  MODULE_FILES     "${CMAKE_CURRENT_SOURCE_DIR}/vtkext/vtk.module"
                   "${CMAKE_CURRENT_SOURCE_DIR}/vtkvolume/vtk.module"
  PROVIDES_MODULES bsr_vtk_modules
  WANT_BY_DEFAULT  ON
  ENABLE_TESTS     OFF)
vtk_module_build(
  MODULES         ${bsr_vtk_modules}
  INSTALL_HEADERS OFF
  PACKAGE         bsr_vtkext
  HEADERS_COMPONENT vtkext
  TARGETS_COMPONENT vtkext)

if(BSR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bsr_io_bench bench/bsr_io_bench.cpp)
  target_compile_definitions(bsr_io_bench PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}")
  target_link_libraries(bsr_io_bench PRIVATE bsr_vtk_bridge benchmark::benchmark bsr_warnings)
  # The new-view loop it shares with bsr_core_bench.
  target_include_directories(bsr_io_bench PRIVATE ${PROJECT_SOURCE_DIR}/bsr_core/bench)
  # The VTK views' cut (a display is needed: xvfb-run -a bin/bsr_view_bench).
  add_executable(bsr_view_bench bench/bsr_view_bench.cpp)
  target_compile_definitions(bsr_view_bench PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}")
  target_link_libraries(bsr_view_bench PRIVATE bsr_vtk_bridge benchmark::benchmark bsr_warnings)
endif()
