# BSR's VTK subclasses as a VTK module (vtk.module), built by vtk_module_build in
# vtk_bridge/CMakeLists.txt. The export header is bsrVtkExtModule.h (BSRVTKEXT_EXPORT).
set(classes
  vtkBSRImageActor
  vtkBSRInteractorStyle
  vtkBSRPlaneWidget
)
vtk_module_add_module(BSR::vtkBSRExt CLASSES ${classes})
# The actor holds a bsr::Renderer (bsr_core) and reads BSR's view from the camera
# (bsr_vtk/camera_sync.hpp).
vtk_module_link(BSR::vtkBSRExt PUBLIC bsr_core PRIVATE bsr_vtk_bridge bsr_warnings)
