// MainWindow: the tracking sources that move the props (head, plane, wand): replay, SpaceMouse,
// ArUco, recording, calibration; the props themselves are drawn by the view set.
#include "main_window.hpp"

#include <QLabel>
#include <QTimer>

#include <vtkTransform.h>

#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "tracking_panel.hpp"

namespace bsr::gui {

void MainWindow::apply_tracking() {
  if (tracking_->apply() > 0) view_set_->note_tracked_poses(vtk::TrackerBridge::now_s());
}

void MainWindow::start_replay(const std::string& log_path) {
  tracking_->start_replay(log_path);
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_replay(tracking::PoseLog log) {
  tracking_->start_replay(std::move(log));
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_spacemouse() {
  tracking_->start_spacemouse();
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_aruco(const std::string& config_path) {
  tracking_->start_aruco(config_path);
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_recording(const std::string& path) {
  tracking_->start_recording(path);
  update_tracking_sources();
}

void MainWindow::stop_recording() {
  const std::string path = tracking_->recording_path();
  if (path.empty()) return;
  const std::size_t n = tracking_->stop_recording();
  show_message(QString("recorded %1 poses to %2").arg(n).arg(QString::fromStdString(path)), 8000);
  update_tracking_sources();
}

bool MainWindow::calibrate_prop(const std::string& prop) {
  const std::optional<app::PropId> id = app::parse_prop_id(prop);
  try {
    if (!id) throw Error("tracking: no prop " + prop);
    tracking_->calibrate(*id);
  } catch (const Error& e) {
    show_message(e.what(), 8000);
    return false;
  }
  show_message(
      QString("%1 calibrated: its pose now is its reference").arg(QString::fromStdString(prop)),
      8000);
  if (tracking_panel_) tracking_panel_->refresh();
  return true;
}

vtk::TrackerBridge& MainWindow::tracker() { return tracking_->bridge(); }

bool MainWindow::replay_finished() const { return tracking_->replay_finished(); }

std::size_t MainWindow::poses_applied() const { return tracking_->poses_applied(); }

void MainWindow::update_tracking_sources() {
  QStringList sources;
  for (const std::string& line : tracking_->sources()) sources << QString::fromStdString(line);
  if (tracking_panel_) tracking_panel_->set_sources(sources);
  const QString text = sources.isEmpty() ? QString() : "tracking: " + sources.join(", ");
  tracking_label_->setText(text);
  tracking_label_->setToolTip(text);
}

void MainWindow::start_tracking_timer() {
  if (!tracking_timer_) {
    tracking_timer_ = new QTimer(this);
    tracking_timer_->setInterval(16);  // about 60 Hz: once per frame
    connect(tracking_timer_, &QTimer::timeout, this, &MainWindow::tracking_tick);
  }
  tracking_timer_->start();
}

void MainWindow::tracking_tick() {
  const double now = vtk::TrackerBridge::now_s();
  // While poses arrive, the VTK views wait for them to pause, as they do for a mouse drag:
  // BSR follows every pose (schedule_render).
  if (tracking_->tick(now) > 0) view_set_->note_tracked_poses(now);
  if (tracking_->take_sources_changed()) update_tracking_sources();
  // The panel a few times a second: rates and latencies are read, not watched.
  if (++tracking_ticks_ % 15 == 0 && tracking_panel_) tracking_panel_->refresh();
}

void MainWindow::set_prop_visible(app::ShownProp prop, bool visible) {
  model_->set_prop_visible(prop, visible);
}

void MainWindow::set_prop_transform(app::ShownProp prop, vtkTransform* transform) {
  model_->set_prop_pose(prop, vtk::to_glm(transform->GetMatrix()));
}

}  // namespace bsr::gui
