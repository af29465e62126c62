# The validation library: what measures a frame against the phantom's analytic truth or a
# reference method (truth_errors), image metrics (image_metrics: SSIM, RMSE, PSNR on OpenCV),
# the statistics reported, random views (rotations.hpp, header-only, also for the core
# suites). Out of the viewer's binary: bsr-bench and the suites link it, bsr-viewer does not.
# OpenCV's core and imgproc (Debian ships no CMake package for them alone).
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)

add_library(bsr_validation STATIC truth_errors.cpp image_metrics.cpp)
target_include_directories(bsr_validation PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(bsr_validation SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(bsr_validation PUBLIC bsr_vtk_bridge bsr_core bsr_phantom glm::glm
                      PRIVATE ${OPENCV_CORE_LIBRARY} ${OPENCV_IMGPROC_LIBRARY} bsr_warnings)
