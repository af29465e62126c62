#pragma once
// The viewer's plane widget: a vtkPlaneWidget that leaves the camera every drag the user did
// not aim at the plane. vtkPlaneWidget takes a press anywhere on its rectangle, and the
// viewer's rectangle covers most of each view, so a user trying to turn the head moved the cut
// instead; and the normal's arrows stand at the rectangle's centre, where a user grabs the
// head. This one takes a press only
//  - on a corner handle (resize), drawn large enough to see and hit;
//  - on the rectangle or its arrows with Shift held (Shift-drag on the outline moves the
//    plane, on an arrow tilts it; Shift+Ctrl spins it, Shift-middle pushes it along its
//    normal, Shift-right scales it);
//  - never while Locked (every press goes to the interactor style).
// A press it does not take is left to the interactor style (it never sets the abort flag).
// The "i" key no longer toggles it in one view alone.
#include <vtkPlaneWidget.h>

#include "bsrVtkExtModule.h"  // BSRVTKEXT_EXPORT

class BSRVTKEXT_EXPORT vtkBSRPlaneWidget : public vtkPlaneWidget {
 public:
  static vtkBSRPlaneWidget* New();
  vtkTypeMacro(vtkBSRPlaneWidget, vtkPlaneWidget)

      vtkSetMacro(Locked, bool);
  vtkGetMacro(Locked, bool);
  vtkBooleanMacro(Locked, bool);

  // What a press of a button at display position (x, y) would do, Shift held or not.
  enum class Target { None, Handle, Normal, Plane };
  Target Pick(int x, int y);
  bool TakesPress(int x, int y, bool shift);

  // Places the handles where the rectangle now is, and sizes them (SizeHandles).
  void UpdatePlacement() override;

 protected:
  vtkBSRPlaneWidget();
  ~vtkBSRPlaneWidget() override = default;
  static void ProcessGatedEvents(vtkObject* object, unsigned long event, void* client_data,
                                 void* call_data);
  void SizeHandles() override;

 private:
  vtkBSRPlaneWidget(const vtkBSRPlaneWidget&) = delete;
  void operator=(const vtkBSRPlaneWidget&) = delete;

  bool Locked = false;
};
