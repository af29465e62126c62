#include "vtkBSRInteractorStyle.h"

#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

vtkStandardNewMacro(vtkBSRInteractorStyle);

void vtkBSRInteractorStyle::OnChar() {
  vtkRenderWindowInteractor* rwi = this->Interactor;
  if (!rwi) return;
  const char key = rwi->GetKeyCode();
  // Every other key of vtkInteractorStyle::OnChar is ignored.
  if (key == 'r' || key == 'R') this->InvokeEvent(FitCameraEvent, nullptr);
}
