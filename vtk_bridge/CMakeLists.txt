# vtk_bridge: everything that speaks VTK (frames as vtkImageData, PNG output; readers, views
# and widgets arrive with the I/O and viewer issues).
add_library(bsr_vtk_bridge
  src/frame_image.cpp
)
add_library(bsr::vtk_bridge ALIAS bsr_vtk_bridge)
target_include_directories(bsr_vtk_bridge PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bsr_vtk_bridge PUBLIC bsr_core ${VTK_LIBRARIES} PRIVATE bsr_warnings)
vtk_module_autoinit(TARGETS bsr_vtk_bridge MODULES ${VTK_LIBRARIES})
