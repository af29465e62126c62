#include "vtkBSRPlaneWidget.h"

#include <vtkAssemblyNode.h>
#include <vtkAssemblyPath.h>
#include <vtkCallbackCommand.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkConeSource.h>
#include <vtkObjectFactory.h>
#include <vtkPlaneSource.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <cmath>

vtkStandardNewMacro(vtkBSRPlaneWidget);

vtkBSRPlaneWidget::vtkBSRPlaneWidget() {
  // Every event goes through the gate first; what passes it goes to vtkPlaneWidget's own
  // dispatch unchanged.
  this->EventCallbackCommand->SetCallback(vtkBSRPlaneWidget::ProcessGatedEvents);
  this->KeyPressActivationOff();
  // Handles a user can see and hit (vtk3DWidget sizes them by this fraction of the view;
  // the viewer's 0.01 drew them a few pixels wide, too small to see on the cut's outline).
  this->SetHandleSize(0.025);
  this->GetHandleProperty()->SetColor(1.0, 0.85, 0.2);
  this->GetSelectedHandleProperty()->SetColor(1.0, 0.3, 0.2);
}

void vtkBSRPlaneWidget::SizeHandles() {
  // vtkPlaneWidget sizes its handles once, when placed, from the constructor's unit square
  // (its PlaceWidget measures the plane source, not the bounds), and then keeps that radius
  // across the first pick: the viewer's handles were 0.04 mm spheres, invisible and never
  // picked. Here they are HandleSize of the view's diagonal at every placement and release
  // (vtk3DWidget::SizeHandles measures the view once it has a renderer; the views are
  // parallel projections, so the depth it measures at does not matter), or of the
  // rectangle's diagonal before there is a renderer.
  const double* o = this->PlaneSource->GetOrigin();
  const double* p1 = this->PlaneSource->GetPoint1();
  const double* p2 = this->PlaneSource->GetPoint2();
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double e = (p1[a] - o[a]) + (p2[a] - o[a]);
    d2 += e * e;
  }
  if (d2 > 0.0 && std::isfinite(d2)) this->InitialLength = std::sqrt(d2);
  const int valid = this->ValidPick;
  this->ValidPick = 1;
  const double radius = this->vtk3DWidget::SizeHandles(1.0);
  this->ValidPick = valid;
  for (int i = 0; i < 4; ++i) this->HandleGeometry[i]->SetRadius(radius);  // the four corners
  for (vtkConeSource* cone : {this->ConeSource, this->ConeSource2}) {
    cone->SetHeight(2.0 * radius);
    cone->SetRadius(radius);
  }
}

void vtkBSRPlaneWidget::UpdatePlacement() {
  this->vtkPlaneWidget::UpdatePlacement();
  this->SizeHandles();
}

vtkBSRPlaneWidget::Target vtkBSRPlaneWidget::Pick(int x, int y) {
  if (!this->CurrentRenderer || !this->CurrentRenderer->IsInViewport(x, y)) return Target::None;
  // The same pickers, in the same order, as vtkPlaneWidget's own button handlers.
  if (this->GetAssemblyPath(x, y, 0.0, this->HandlePicker)) return Target::Handle;
  vtkAssemblyPath* path = this->GetAssemblyPath(x, y, 0.0, this->PlanePicker);
  if (!path) return Target::None;
  vtkProp* prop = path->GetFirstNode()->GetViewProp();
  if (prop == this->ConeActor || prop == this->LineActor || prop == this->ConeActor2 ||
      prop == this->LineActor2) {
    return Target::Normal;
  }
  return Target::Plane;
}

bool vtkBSRPlaneWidget::TakesPress(int x, int y, bool shift) {
  if (this->Locked) return false;
  switch (this->Pick(x, y)) {
    case Target::Handle:
      return true;
    case Target::Normal:  // its arrows stand at the rectangle's centre, where users grab
    case Target::Plane:
      return shift;
    case Target::None:
      return false;
  }
  return false;
}

void vtkBSRPlaneWidget::ProcessGatedEvents(vtkObject* object, unsigned long event,
                                           void* client_data, void* call_data) {
  auto* self = static_cast<vtkBSRPlaneWidget*>(client_data);
  if (event == vtkCommand::LeftButtonPressEvent || event == vtkCommand::MiddleButtonPressEvent ||
      event == vtkCommand::RightButtonPressEvent || event == vtkCommand::StartPinchEvent) {
    vtkRenderWindowInteractor* i = self->Interactor;
    const int* p = i->GetEventPosition();
    if (!self->TakesPress(p[0], p[1], i->GetShiftKey() != 0)) {
      // Not ours: the widget stays in its Start state, so the moves and the release that
      // follow pass through it to the interactor style as well.
      return;
    }
  }
  vtkPlaneWidget::ProcessEvents(object, event, client_data, call_data);
}
