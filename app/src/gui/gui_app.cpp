#include "gui_app.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QFutureWatcher>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSurfaceFormat>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>

#include <cstdio>
#include <memory>
#include <optional>

#include "bsr/error.hpp"
#include "main_window.hpp"
#include "session.hpp"

namespace bsr::gui {

void add_gui_options(CLI::App& app, GuiOptions& o) {
  app::add_scene_options(&app, o.scene);
  app.add_option("--raycast", o.raycast, "The ray cast view: raycast-cpu or raycast-gpu")
      ->capture_default_str();
  app.add_option("--session", o.session,
                 "Reopen a saved session (files, substances, camera, plane)");
  app.add_option("--replay", o.replay,
                 "Drive the head, plane and wand props from a recorded pose log (CSV)");
  app.add_flag("--spacemouse", o.spacemouse,
               "Drive the head, plane and wand with a 3Dconnexion SpaceMouse (hidapi)");
  app.add_option("--screenshot", o.screenshot,
                 "Open the window, render once, save the visible views to this PNG, exit");
}

namespace {

// The result of loading: a scene ready for the window, or the one-line error that stopped it.
struct Loaded {
  std::optional<SceneInput> input;
  std::string error;
};

std::string describe(const app::SceneOptions& o) {
  if (o.phantom) return "the phantom";
  return o.files.empty() ? o.intensity : o.files[0];
}

// Owns the window and replaces it when the user opens something else, only once that has
// loaded: a failed load leaves the current window as it was.
class Controller {
 public:
  Controller(QApplication& qt, vtk::VtkMethod raycast, bool interactive)
      : qt_(qt), raycast_(raycast), interactive_(interactive) {}

  MainWindow* window() const { return window_.get(); }

  // Loads on a worker thread behind a progress dialog (the event loop keeps running, so the
  // window never freezes; Cancel abandons the load). Returns the error, empty on success.
  std::string open(const app::SceneOptions& scene, const std::optional<app::Session>& session) {
    QProgressDialog progress(QString::fromStdString("Loading " + describe(scene) + " ..."),
                             "Cancel", 0, 0, window_.get());
    progress.setWindowModality(Qt::WindowModal);
    progress.setMinimumDuration(300);
    QFutureWatcher<Loaded> watcher;
    const vtk::VtkMethod raycast = raycast_;
    // Reading, BSR's surface determination and VTK's surface extraction all run here, off
    // the GUI thread; only what needs the window's OpenGL context is left for it.
    watcher.setFuture(QtConcurrent::run([scene, raycast] {
      Loaded l;
      try {
        app::AppScene loaded = app::load_app_scene("bsr-viewer", scene);
        SceneInput input;
        input.volume = loaded.volume;
        input.substances = std::move(loaded.substances);
        input.title = loaded.what;
        input.raycast = raycast;
        input.source = scene;
        prepare(input);
        l.input = std::move(input);
      } catch (const std::exception& e) {
        l.error = e.what();
      }
      return l;
    }));
    while (!watcher.isFinished()) {
      qt_.processEvents(QEventLoop::WaitForMoreEvents, 50);
      if (progress.wasCanceled()) {
        watcher.waitForFinished();  // the readers cannot be interrupted; the result is dropped
        return "loading " + describe(scene) + " cancelled";
      }
    }
    progress.reset();
    Loaded loaded = watcher.result();
    if (!loaded.input) return fail(loaded.error);
    try {
      auto next = std::make_unique<MainWindow>(std::move(*loaded.input));
      if (session) next->apply_session(*session);
      QObject::connect(next.get(), &MainWindow::openRequested, next.get(),
                       [this](const app::SceneOptions& o) {
                         QTimer::singleShot(0, [this, o] { open(o, std::nullopt); });
                       });
      QObject::connect(next.get(), &MainWindow::sessionOpenRequested, next.get(),
                       [this](const QString& path) {
                         QTimer::singleShot(0, [this, path] { open_session(path.toStdString()); });
                       });
      if (window_) next->resize(window_->size());
      window_ = std::move(next);
      window_->show();
      window_->render_all();
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    return {};
  }

  std::string open_session(const std::string& path) {
    app::Session s;
    try {
      s = app::load_session(path);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    return open(s.scene, s);
  }

 private:
  std::string fail(const std::string& error) {
    if (interactive_)
      QMessageBox::critical(window_.get(), "bsr-viewer", QString::fromStdString(error));
    std::fprintf(stderr, "bsr-viewer: %s\n", error.c_str());
    return error;
  }

  QApplication& qt_;
  vtk::VtkMethod raycast_;
  bool interactive_;
  std::unique_ptr<MainWindow> window_;
};

}  // namespace

int run_gui(const GuiOptions& o, int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication qt(argc, argv);
  app::SceneOptions scene = o.scene;
  if (scene.files.empty() && scene.intensity.empty()) scene.phantom = true;
  const vtk::VtkMethod raycast = vtk::parse_vtk_method(o.raycast);
  if (raycast == vtk::VtkMethod::Surface) {
    throw Error("--raycast must be raycast-cpu or raycast-gpu");
  }
  Controller controller(qt, raycast, o.screenshot.empty());
  const std::string error =
      o.session.empty() ? controller.open(scene, std::nullopt) : controller.open_session(o.session);
  if (!error.empty()) return 1;
  MainWindow* window = controller.window();
  if (!o.replay.empty()) window->start_replay(o.replay);
  if (o.spacemouse) window->start_spacemouse();
  if (!o.screenshot.empty()) {
    int status = 0;
    QTimer::singleShot(0, window, [&] {
      try {
        controller.window()->save_screenshot(o.screenshot);
        std::printf("wrote %s\n", o.screenshot.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
        status = 1;
      }
      qt.exit(status);
    });
    qt.exec();
    return status;
  }
  return qt.exec();
}

}  // namespace bsr::gui
