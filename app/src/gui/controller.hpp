#pragma once
#include <memory>
#include <optional>
#include <string>

#include "bsr_vtk/vtk_view.hpp"
#include "recent_files.hpp"
#include "scene_options.hpp"
#include "session.hpp"

namespace bsr::gui {

class MainWindow;

// Owns the window and replaces it when the user opens something else (File > Open, a drop, a
// session), only once that has loaded: a failed load leaves the current window as it was.
class Controller {
 public:
  // interactive: errors also go to a message box (not for --screenshot runs and tests).
  // recent_path: the recent files list (app/src/recent_files.hpp) to read and keep; empty, the
  // list lives in memory only.
  Controller(vtk::VtkMethod raycast, bool interactive, const std::string& recent_path = {});
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  MainWindow* window() const { return window_.get(); }

  // Loads on a worker thread behind a progress dialog (the event loop keeps running, so the
  // window never freezes; Cancel abandons the load). Returns the one-line error, empty on
  // success.
  std::string open(const app::SceneOptions& scene, const std::optional<app::Session>& session);
  std::string open_session(const std::string& path);
  const app::RecentFiles& recent() const { return recent_; }

 private:
  // open() and open_session(): on success the window replaced, and `remember` (the scene's
  // files or the session) put first in the recent list.
  std::string open_as(const app::SceneOptions& scene, const std::optional<app::Session>& session,
                      const std::optional<app::RecentEntry>& remember);
  std::string fail(const std::string& error);
  // A fault of the recent list (unreadable, unwritable) is not the document's: it goes to the
  // status bar and stderr (printed: already on stderr), and the open goes on.
  void recent_fault(const std::string& error, bool printed = false);

  vtk::VtkMethod raycast_;
  bool interactive_;
  app::RecentFiles recent_;
  std::string recent_load_error_;  // shown once, in the first window
  std::unique_ptr<MainWindow> window_;
};

}  // namespace bsr::gui
