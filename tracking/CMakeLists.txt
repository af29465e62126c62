# tracking: 6-DOF prop sources, filters and calibration. No VTK: poses in GLM doubles, the
# project's error type and polar decomposition from bsr_core (the bridge to vtkTransform lives
# in vtk_bridge).
add_library(bsr_tracking
  src/pose.cpp
  src/one_euro_filter.cpp
  src/pose_log.cpp
  src/spacemouse.cpp
)
add_library(bsr::tracking ALIAS bsr_tracking)
target_include_directories(bsr_tracking PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_tracking PUBLIC bsr_core glm::glm PRIVATE bsr_warnings)
