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
)
add_library(bsr::tracking ALIAS bsr_tracking)
target_include_directories(bsr_tracking PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_tracking PUBLIC bsr_core glm::glm PRIVATE bsr_warnings)
# hidapi's hidraw implementation (Debian libhidapi-dev): the SpaceMouse without a vendor SDK.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
target_link_libraries(bsr_tracking PRIVATE PkgConfig::HIDAPI)
