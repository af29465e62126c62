# tracking: 6-DOF prop sources, filters and calibration. No VTK: poses in GLM doubles, the
# project's error type and polar decomposition from bsr_core (the bridge to vtkTransform lives
# in vtk_bridge).
add_library(bsr_tracking
  src/pose.cpp
  src/one_euro_filter.cpp
  src/pose_log.cpp
  src/spacemouse.cpp
  src/spacemouse_source.cpp
  src/hidapi_backend.cpp
  src/camera_intrinsics.cpp
  src/aruco_tracker.cpp
  src/aruco_source.cpp
)
add_library(bsr::tracking ALIAS bsr_tracking)
target_include_directories(bsr_tracking PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_tracking PUBLIC bsr_core bsr_io_files glm::glm PRIVATE bsr_warnings)
# hidapi's hidraw implementation (Debian libhidapi-dev): the SpaceMouse without a vendor SDK.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
target_link_libraries(bsr_tracking PRIVATE PkgConfig::HIDAPI)
# ArUco markers (Debian libopencv-contrib-dev), pose by calib3d, frames by videoio. Debian
# ships no CMake package for OpenCV's modules one by one.
find_path(OPENCV_ARUCO_INCLUDE_DIR opencv2/aruco.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc calib3d aruco videoio)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND BSR_TRACKING_OPENCV ${OPENCV_${module}_LIBRARY})
endforeach()
target_include_directories(bsr_tracking SYSTEM PUBLIC ${OPENCV_ARUCO_INCLUDE_DIR})
target_link_libraries(bsr_tracking PUBLIC ${BSR_TRACKING_OPENCV})
