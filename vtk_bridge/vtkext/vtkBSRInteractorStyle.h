#pragma once
// The viewer's interactor style: VTK's trackball camera without the keys that change one
// view alone. vtkInteractorStyle's keys act on the renderer under the pointer only (w and s:
// wireframe and surface, 3: stereo, p: pick, f: fly to, e and q: quit the application), so
// one view would silently stop matching the others. Here every key is ignored but r, which
// invokes FitCameraEvent instead of fitting every visible prop: the window fits the volume
// (the wand reaches far outside the head, and fitting it made the head small), and the
// camera is shared, so every view follows.
#include <vtkCommand.h>
#include <vtkInteractorStyleTrackballCamera.h>

#include "bsrVtkExtModule.h"  // BSRVTKEXT_EXPORT

class BSRVTKEXT_EXPORT vtkBSRInteractorStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static vtkBSRInteractorStyle* New();
  vtkTypeMacro(vtkBSRInteractorStyle, vtkInteractorStyleTrackballCamera)

      enum {
        FitCameraEvent = vtkCommand::UserEvent + 301
      };

  void OnChar() override;

 protected:
  vtkBSRInteractorStyle() = default;
  ~vtkBSRInteractorStyle() override = default;

 private:
  vtkBSRInteractorStyle(const vtkBSRInteractorStyle&) = delete;
  void operator=(const vtkBSRInteractorStyle&) = delete;
};
