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

#include "bsr/error.hpp"
#include "main_window.hpp"

namespace bsr::gui {

void add_gui_options(CLI::App& app, GuiOptions& o) {
  app::add_scene_options(&app, o.scene);
  app.add_option("--raycast", o.raycast, "The ray cast view: raycast-cpu or raycast-gpu")
      ->capture_default_str();
  app.add_option("--screenshot", o.screenshot,
                 "Open the window, render once, save the visible views to this PNG, exit");
}

namespace {

// The result of loading: a scene, or the one-line error that stopped it.
struct Loaded {
  std::optional<app::AppScene> scene;
  std::string error;
};

}  // namespace

int run_gui(const GuiOptions& o, int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication qt(argc, argv);
  app::SceneOptions scene_options = o.scene;
  if (scene_options.files.empty() && scene_options.intensity.empty()) scene_options.phantom = true;
  const vtk::VtkMethod raycast = vtk::parse_vtk_method(o.raycast);
  if (raycast == vtk::VtkMethod::Surface)
    throw Error("--raycast must be raycast-cpu or raycast-gpu");

  // Loading (reading or rasterising, surface determination) runs on a worker thread; the
  // dialog keeps the event loop, so the window never freezes, and Cancel abandons the load.
  QProgressDialog progress(
      "Loading " +
          QString::fromStdString(scene_options.phantom         ? "the phantom"
                                 : scene_options.files.empty() ? scene_options.intensity
                                                               : scene_options.files[0]) +
          " ...",
      "Cancel", 0, 0);
  progress.setMinimumDuration(300);
  QFutureWatcher<Loaded> watcher;
  QObject::connect(&watcher, &QFutureWatcher<Loaded>::finished, &progress, &QProgressDialog::reset);
  watcher.setFuture(QtConcurrent::run([scene_options] {
    Loaded l;
    try {
      l.scene = app::load_app_scene("bsr-viewer", scene_options);
    } catch (const std::exception& e) {
      l.error = e.what();
    }
    return l;
  }));
  while (!watcher.isFinished()) {
    qt.processEvents(QEventLoop::WaitForMoreEvents, 50);
    if (progress.wasCanceled()) {
      std::fprintf(stderr, "bsr-viewer: loading cancelled\n");
      watcher.waitForFinished();  // the readers cannot be interrupted; their result is dropped
      return 1;
    }
  }
  Loaded loaded = watcher.result();
  if (!loaded.scene) {
    if (o.screenshot.empty())
      QMessageBox::critical(nullptr, "bsr-viewer", QString::fromStdString(loaded.error));
    throw Error(loaded.error);
  }
  SceneInput input;
  input.volume = loaded.scene->volume;
  input.substances = loaded.scene->substances;
  input.title = loaded.scene->what;
  input.raycast = raycast;
  MainWindow window(std::move(input));
  window.show();
  if (!o.screenshot.empty()) {
    int status = 0;
    QTimer::singleShot(0, &window, [&] {
      try {
        window.save_screenshot(o.screenshot);
        std::printf("wrote %s\n", o.screenshot.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
        status = 1;
      }
      qt.exit(status);
    });
    return qt.exec();
  }
  window.render_all();
  return qt.exec();
}

}  // namespace bsr::gui
