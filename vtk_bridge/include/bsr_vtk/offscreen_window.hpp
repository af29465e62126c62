#pragma once
#include <string>

#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

namespace bsr::vtk {

// Opens one connection to the X display and holds it for the rest of the process. An X server
// resets when its last client disconnects (Xvfb's default, so xvfb-run's), and refuses a
// connection opened while it does; VTK's window then calls abort() ("bad X server
// connection"). Views made and dropped one after another (the bench) hit that moment within
// minutes. Throws bsr::Error naming `what` when there is no display to open.
void hold_display(const std::string& what);

// An offscreen render window, after hold_display(what).
vtkSmartPointer<vtkRenderWindow> new_offscreen_window(const std::string& what);

}  // namespace bsr::vtk
