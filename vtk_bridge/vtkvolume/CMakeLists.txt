# BSR's volume mapper subclass as a VTK module of its own (vtk.module), below the viewer's VTK
# views (bsr_vtk_bridge links it; BSR::vtkBSRExt, which links bsr_vtk_bridge, cannot be).
# Built by vtk_module_build in vtk_bridge/CMakeLists.txt; export header bsrVtkVolumeModule.h.
set(classes
  vtkBSRPrismRayCastMapper
)
vtk_module_add_module(BSR::vtkBSRVolume CLASSES ${classes})
vtk_module_link(BSR::vtkBSRVolume PRIVATE bsr_warnings)
