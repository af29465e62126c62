# bsr_phantom: the analytic phantoms (a head, a gyrified cortex) with their exact truth, out of
# bsr_core's API: the viewer's built-in scene (--phantom) and the validation's truth. C++20,
# GLM and OpenMP over bsr_core's public headers.
add_library(bsr_phantom src/phantom.cpp)
target_include_directories(bsr_phantom PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_phantom PUBLIC bsr_core glm::glm PRIVATE OpenMP::OpenMP_CXX bsr_warnings)
