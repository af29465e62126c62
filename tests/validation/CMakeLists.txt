# The validation library: what measures a frame against the phantom's analytic truth or a
# reference method (truth_errors), the statistics reported, random views (rotations.hpp,
# header-only, also for the core suites). Out of the viewer's binary: bsr-bench and the suites
# link it, bsr-viewer does not.
add_library(bsr_validation STATIC truth_errors.cpp)
target_include_directories(bsr_validation PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bsr_validation PUBLIC bsr_vtk_bridge bsr_core glm::glm PRIVATE bsr_warnings)
