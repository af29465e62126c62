#include "controller.hpp"

#include <QCoreApplication>
#include <QFutureWatcher>
#include <QMessageBox>
#include <QProgressDialog>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>

#include <cstdio>

#include "main_window.hpp"

namespace bsr::gui {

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

}  // namespace

Controller::Controller(vtk::VtkMethod raycast, bool interactive, const std::string& recent_path)
    : raycast_(raycast), interactive_(interactive), recent_(recent_path) {
  try {
    recent_.load();
  } catch (const std::exception& e) {
    recent_load_error_ = e.what();
    std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
  }
}

Controller::~Controller() = default;

void Controller::recent_fault(const std::string& error, bool printed) {
  if (!printed) std::fprintf(stderr, "bsr-viewer: %s\n", error.c_str());
  if (window_) window_->show_message(QString::fromStdString("recent files: " + error), 10000);
}

std::string Controller::open(const app::SceneOptions& scene,
                             const std::optional<app::Session>& session) {
  return open_as(scene, session, app::recent_entry_for(scene));
}

std::string Controller::open_as(const app::SceneOptions& scene,
                                const std::optional<app::Session>& session,
                                const std::optional<app::RecentEntry>& remember) {
  // Asked before the load, not after it: the user should not wait for a file only to be
  // told the open scene has unsaved changes.
  if (window_ && !window_->confirm_discard()) {
    return "opening " + describe(scene) + " cancelled: the open scene has unsaved changes";
  }
  // No parent: the window it would belong to may be replaced (and so deleted, with its
  // children) before this stack object goes.
  QProgressDialog progress(QString::fromStdString("Loading " + describe(scene) + " ..."), "Cancel",
                           0, 0);
  progress.setWindowModality(Qt::ApplicationModal);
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
      input.warnings = loaded.warnings;
      prepare(input);
      l.input = std::move(input);
    } catch (const std::exception& e) {
      l.error = e.what();
    }
    return l;
  }));
  while (!watcher.isFinished()) {
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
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
    // Without a user (--screenshot, tests), nothing may wait on a dialog.
    if (!interactive_) next->set_unsaved_prompt([] { return MainWindow::UnsavedAnswer::Discard; });
    if (session) next->apply_session(*session);
    QObject::connect(next.get(), &MainWindow::openRequested, next.get(),
                     [this](const app::SceneOptions& o) {
                       QTimer::singleShot(0, [this, o] { open(o, std::nullopt); });
                     });
    QObject::connect(next.get(), &MainWindow::sessionOpenRequested, next.get(),
                     [this](const QString& path) {
                       QTimer::singleShot(0, [this, path] { open_session(path.toStdString()); });
                     });
    QObject::connect(next.get(), &MainWindow::recentClearRequested, next.get(), [this] {
      try {
        recent_.clear();
      } catch (const std::exception& e) {
        recent_fault(e.what());
      }
      if (window_) window_->set_recent(recent_.entries());
    });
    // A user's first window opens maximised (the views get most of the screen); a window
    // that replaces another takes its place and size. Without a user the size is fixed, so
    // screenshots are alike on every machine.
    const bool maximised = window_ ? window_->isMaximized() : interactive_;
    if (window_ && !maximised) next->resize(window_->size());
    window_ = std::move(next);
    if (maximised) {
      window_->showMaximized();
    } else {
      window_->show();
    }
    window_->render_all();
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  if (!recent_load_error_.empty()) {
    recent_fault(recent_load_error_ + " (the list starts empty)", true);
    recent_load_error_.clear();
  }
  if (remember) {
    try {
      recent_.add(*remember);
    } catch (const std::exception& err) {
      recent_fault(err.what());
    }
  }
  window_->set_recent(recent_.entries());
  return {};
}

std::string Controller::open_session(const std::string& path) {
  app::Session s;
  try {
    s = app::load_session(path);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return open_as(s.scene, s, app::recent_session(path));
}

std::string Controller::fail(const std::string& error) {
  if (interactive_)
    QMessageBox::critical(window_.get(), "bsr-viewer", QString::fromStdString(error));
  std::fprintf(stderr, "bsr-viewer: %s\n", error.c_str());
  return error;
}

}  // namespace bsr::gui
