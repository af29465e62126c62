// MainWindow: what it reads and writes: dropped files, presets, sessions, screenshots.
#include "main_window.hpp"

#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QImage>
#include <QMessageBox>
#include <QUndoStack>
#include <QtConcurrent/QtConcurrent>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "slice_panel.hpp"
#include "substance_table.hpp"
#include "tracking_panel.hpp"
#include "view_pane.hpp"

namespace bsr::gui {

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (urls.isEmpty() || !urls[0].isLocalFile()) return;
  const QString f = urls[0].toLocalFile();
  if (f.endsWith(".json")) {
    emit sessionOpenRequested(f);
    return;
  }
  app::SceneOptions o;
  o.files = {f.toStdString()};
  emit openRequested(o);
}

std::size_t MainWindow::apply_preset(const app::Preset& preset) {
  std::size_t matched = 0;
  edit_substances(QString::fromStdString("the preset " + preset.name),
                  [&] { matched = model_->apply_preset(preset); });
  return matched;
}

app::Session MainWindow::session() {
  // The camera as it is now, even mid-burst (the model takes it at the next render).
  view_set_->pull_camera();
  app::Session s = model_->to_session();
  s.calibrations = tracking_->bridge().calibrations();
  return s;
}

void MainWindow::apply_session(const app::Session& s) {
  // The model checks all of it first and changes nothing if any of it is refused.
  model_->apply_session(s);
  undo_->clear();  // the edits before it are not this session's to undo
  // The session's calibrations replace the window's: a prop it does not calibrate has none.
  tracking_->replace_calibrations(s.calibrations);
  if (tracking_panel_) tracking_panel_->refresh();
  render_all();
}

void MainWindow::save_session_to(const std::string& path) {
  app::save_session(session(), path);
  model_->mark_saved();
}

bool MainWindow::confirm_discard() {
  if (!model_->modified()) return true;
  UnsavedAnswer answer = UnsavedAnswer::Cancel;
  if (unsaved_prompt_) {
    answer = unsaved_prompt_();
  } else {
    const auto button = QMessageBox::question(
        this, "bsr-viewer",
        "The substances, the plane or the views changed since the session was opened or "
        "saved. Save the session first?",
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    answer = button == QMessageBox::Save      ? UnsavedAnswer::Save
             : button == QMessageBox::Discard ? UnsavedAnswer::Discard
                                              : UnsavedAnswer::Cancel;
  }
  if (answer == UnsavedAnswer::Discard) return true;
  if (answer == UnsavedAnswer::Cancel) return false;
  const QString f =
      QFileDialog::getSaveFileName(this, "Save the session", "session.json", "Sessions (*.json)");
  if (f.isEmpty()) return false;  // no file chosen: nothing saved, so nothing may go
  try {
    save_session_to(f.toStdString());
  } catch (const std::exception& e) {
    QMessageBox::warning(this, "bsr-viewer", e.what());
    return false;
  }
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (confirm_discard()) {
    event->accept();
  } else {
    event->ignore();
  }
}

MainWindow::~MainWindow() {
  if (model_) model_->unsubscribe(model_listener_);
  // The tracking side goes first: its ArUco thread publishes into its bridge, and a recording
  // still running is written now. Then what listens to the model, while the model is there.
  tracking_.reset();
  delete slice_panel_;
  for (SlicePanel*& s : slices_) {
    delete s;
    s = nullptr;
  }
  view_set_.reset();
}

void MainWindow::save_screenshot(const std::string& path, int only) {
  wait_for_views();
  render_all();
  if (only < 0 && model_->layout() == app::Layout::FourUp) {
    // The four-up layout as it is on screen: the slices with their overlays, and BSR. Qt
    // grabs the widgets; a render window is a native window it cannot grab (view_pane.hpp),
    // so each shown pane's last frame is read from VTK and laid in its place.
    QImage shot = views_area_->grab().toImage().convertToFormat(QImage::Format_RGBA8888);
    const double ratio = shot.devicePixelRatio();
    for (int i = 0; i < kViewCount; ++i) {
      if (!panes_[i]->isVisible()) continue;
      const Frame view = vtk::read_window(panes_[i]->window());
      const QPoint at = panes_[i]->view_widget()->mapTo(views_area_, QPoint(0, 0)) * ratio;
      for (int y = 0; y < view.height; ++y) {
        const int row = at.y() + y;
        const int x0 = std::max(0, -at.x());
        const int x1 = std::min(view.width, shot.width() - at.x());
        if (row < 0 || row >= shot.height() || x1 <= x0) continue;
        std::memcpy(shot.scanLine(row) + static_cast<std::size_t>(at.x() + x0) * 4,
                    view.rgba.data() + (static_cast<std::size_t>(y) * view.width + x0) * 4,
                    static_cast<std::size_t>(x1 - x0) * 4);
      }
    }
    Frame f;
    f.width = shot.width();
    f.height = shot.height();
    f.rgba.resize(f.pixel_count() * 4);
    for (int y = 0; y < f.height; ++y) {
      std::memcpy(f.rgba.data() + static_cast<std::size_t>(y) * f.width * 4, shot.constScanLine(y),
                  static_cast<std::size_t>(f.width) * 4);
    }
    vtk::write_png(f, path);
    return;
  }
  vtk::write_png(
      view_set_->screenshot(only < 0 ? std::nullopt
                                     : std::optional<app::ViewId>(static_cast<app::ViewId>(only))),
      path);
}

}  // namespace bsr::gui
