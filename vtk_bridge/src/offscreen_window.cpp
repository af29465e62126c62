#include "bsr_vtk/offscreen_window.hpp"

#include <cstdlib>
#include <mutex>

#include "bsr/error.hpp"

// Last: Xlib's macros (None, Status, Bool) would rename identifiers in the headers above.
#include <X11/Xlib.h>

namespace bsr::vtk {

void hold_display(const std::string& what) {
  static std::mutex mutex;
  static Display* held = nullptr;  // never closed: the process's exit closes it
  const std::lock_guard<std::mutex> lock(mutex);
  if (held) return;
  held = XOpenDisplay(nullptr);
  if (!held) {
    const char* name = std::getenv("DISPLAY");
    throw Error(what + " needs an X display for OpenGL, and " +
                (name && *name ? "DISPLAY=" + std::string(name) + " cannot be opened"
                               : std::string("DISPLAY is not set")) +
                "; run it under xvfb-run");
  }
}

vtkSmartPointer<vtkRenderWindow> new_offscreen_window(const std::string& what) {
  hold_display(what);
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  return window;
}

}  // namespace bsr::vtk
