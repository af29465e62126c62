#pragma once
#include <memory>
#include <optional>
#include <string>

#include "bsr_vtk/vtk_view.hpp"
#include "scene_options.hpp"
#include "session.hpp"

namespace bsr::gui {

class MainWindow;

// Owns the window and replaces it when the user opens something else (File > Open, a drop, a
// session), only once that has loaded: a failed load leaves the current window as it was.
class Controller {
 public:
  // interactive: errors also go to a message box (not for --screenshot runs and tests).
  Controller(vtk::VtkMethod raycast, bool interactive);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  MainWindow* window() const { return window_.get(); }

  // Loads on a worker thread behind a progress dialog (the event loop keeps running, so the
  // window never freezes; Cancel abandons the load). Returns the one-line error, empty on
  // success.
  std::string open(const app::SceneOptions& scene, const std::optional<app::Session>& session);
  std::string open_session(const std::string& path);

 private:
  std::string fail(const std::string& error);

  vtk::VtkMethod raycast_;
  bool interactive_;
  std::unique_ptr<MainWindow> window_;
};

}  // namespace bsr::gui
