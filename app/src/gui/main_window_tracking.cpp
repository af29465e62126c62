// MainWindow: the props (head, plane, wand) and the tracking sources that move them: replay,
// SpaceMouse, ArUco, recording, calibration.
#include "main_window.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QLabel>
#include <QStatusBar>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>

#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "aruco_config.hpp"
#include "aruco_thread.hpp"
#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/model_loader.hpp"
#include "tracking_panel.hpp"

namespace bsr::gui {

void MainWindow::build_props() {
  const char* const files[kPropCount] = {"stereotactic_frame.vtp", "wand.vtp"};
  const double colours[kPropCount][3] = {{0.6, 0.65, 0.75}, {0.2, 0.85, 0.3}};
  const Volume& v = model_->volume();
  const glm::dvec3 c = v.center_world();
  const double r = v.bounding_radius_mm();
  // Where the props start until a tracker moves them: the frame's ring below the centre,
  // the wand's tip outside the volume, anterior-left-superior, pointing at the centre.
  auto frame = vtkSmartPointer<vtkTransform>::New();
  frame->Translate(c.x, c.y, c.z - 0.3 * r);
  auto wand = vtkSmartPointer<vtkTransform>::New();
  const glm::dvec3 d = glm::normalize(glm::dvec3(1.0, -1.0, 1.0));
  const glm::dvec3 tip = c + 0.9 * r * d;
  wand->Translate(tip.x, tip.y, tip.z);
  // Turn +z (the shaft, away from the tip) onto d: about z x d by the angle between them.
  const glm::dvec3 axis = glm::cross(glm::dvec3(0, 0, 1), d);
  wand->RotateWXYZ(glm::degrees(std::acos(d.z)), axis.x, axis.y, axis.z);
  vtkTransform* poses[kPropCount] = {frame, wand};
  for (int p = 0; p < kPropCount; ++p) {
    vtkSmartPointer<vtkPolyData> model;
    try {
      model = vtk::load_model(std::string(BSR_RESOURCE_DIR) + "/models/" + files[p]);
    } catch (const Error& e) {
      show_message(e.what(), 8000);  // the viewer works without its props
      continue;
    }
    for (int i = 0; i < kViewCount; ++i) {
      auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
      mapper->SetInputData(model);
      auto actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(colours[p][0], colours[p][1], colours[p][2]);
      actor->GetProperty()->SetSpecular(0.3);
      actor->SetUserTransform(poses[p]);
      actor->SetVisibility(model_->prop_visible(static_cast<app::PropId>(p)) ? 1 : 0);
      vtkRenderer* renderers[kViewCount] = {bsr_renderer_, raycast_->renderer(),
                                            surface_->renderer()};
      renderers[i]->AddActor(actor);
      props_[static_cast<std::size_t>(p)][static_cast<std::size_t>(i)] = actor;
    }
  }
}

void MainWindow::apply_tracking() {
  const auto updates = tracker_.take();
  if (updates.empty()) return;
  const Volume& v = model_->volume();
  const glm::dvec3 c = v.center_world();
  bool moved_widgets = false;
  for (const auto& u : updates) {
    if (!u.transform) continue;  // stale or lost: the prop holds still
    ++poses_applied_;
    vtkMatrix4x4* m = u.transform->GetMatrix();
    if (u.prop == "head") {
      // The head turning by R is the camera turning by R^T about the volume's centre.
      if (!have_camera_reference_) {
        camera_->GetPosition(camera_reference_[0]);
        camera_->GetFocalPoint(camera_reference_[1]);
        camera_->GetViewUp(camera_reference_[2]);
        have_camera_reference_ = true;
      }
      glm::dmat3 r;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r[j][i] = m->GetElement(i, j);
      }
      const glm::dmat3 rt = glm::transpose(r);
      auto about_centre = [&](const double* p) {
        return c + rt * (glm::dvec3(p[0], p[1], p[2]) - c);
      };
      const glm::dvec3 pos = about_centre(camera_reference_[0]);
      const glm::dvec3 focal = about_centre(camera_reference_[1]);
      const glm::dvec3 up = rt * glm::dvec3(camera_reference_[2][0], camera_reference_[2][1],
                                            camera_reference_[2][2]);
      camera_->SetPosition(pos.x, pos.y, pos.z);
      camera_->SetFocalPoint(focal.x, focal.y, focal.z);
      camera_->SetViewUp(up.x, up.y, up.z);
    } else if (u.prop == "plane") {
      const double h = v.bounding_radius_mm();
      auto place = [&](double x, double z) {
        double in[4] = {x, 0.0, z, 1.0}, out[4];
        m->MultiplyPoint(in, out);
        return c + glm::dvec3(out[0], out[1], out[2]);
      };
      set_plane(place(-h, -h), place(h, -h), place(-h, h));
      moved_widgets = true;
    } else if (u.prop == "wand") {
      auto t = vtkSmartPointer<vtkTransform>::New();
      t->Translate(c.x, c.y, c.z);
      t->Concatenate(u.transform);
      set_prop_transform(kWand, t);
    }
  }
  if (moved_widgets) render_all();  // a camera change renders by itself (on_camera_modified)
}

void MainWindow::start_replay(const std::string& log_path) {
  start_replay(tracking::read_pose_log(log_path));
  replay_name_ = "replay " + std::filesystem::path(log_path).filename().string();
  update_tracking_sources();
}

void MainWindow::start_replay(tracking::PoseLog log) {
  replay_ = std::make_unique<tracking::PoseReplay>(std::move(log));
  replay_name_ = "replay";
  replay_->start(vtk::TrackerBridge::now_s());
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_spacemouse() {
  if (!spacemouse_) {
    spacemouse_ = std::make_unique<tracking::SpaceMouseSource>(tracking::make_hidapi_backend());
  }
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_aruco(const std::string& config_path) {
  const tracking::ArucoSourceConfig config = app::read_aruco_config(config_path);
  aruco_.reset();  // one camera at a time: the old thread stops before the new one opens
  tracker_.set_stale_after(config.stale_after_s);
  for (const auto& t : config.aruco.targets) {
    tracker_.set_filter(t.prop, config.filter, tracking::OneEuroParameters{1.0, 0.02, 1.0});
  }
  // The camera, intrinsics and video are opened here; their faults name the configuration.
  aruco_ =
      io::guard_file(config_path, [&] { return std::make_unique<ArucoThread>(config, tracker_); });
  update_tracking_sources();
  start_tracking_timer();
}

void MainWindow::start_recording(const std::string& path) {
  // Fail now, not at the end of the session, if the folder cannot take the file.
  const auto folder = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw Error(path + ": cannot record there (no folder " + folder.string() + ")");
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw Error(path + ": cannot record there (it is a folder or another non-regular file)");
  }
  record_path_ = path;
  tracker_.start_recording();
  update_tracking_sources();
}

void MainWindow::stop_recording() {
  if (record_path_.empty()) return;
  const tracking::PoseLog log = tracker_.stop_recording();
  const std::string path = record_path_;
  record_path_.clear();
  app::write_file_atomically(path, tracking::format_pose_log(log));
  show_message(
      QString("recorded %1 poses to %2").arg(log.records.size()).arg(QString::fromStdString(path)),
      8000);
  update_tracking_sources();
}

bool MainWindow::calibrate_prop(const std::string& prop) {
  try {
    tracker_.calibrate_to_reference(prop);
  } catch (const Error& e) {
    show_message(e.what(), 8000);
    return false;
  }
  show_message(
      QString("%1 calibrated: its pose now is its reference").arg(QString::fromStdString(prop)),
      8000);
  apply_tracking();
  if (tracking_panel_) tracking_panel_->refresh();
  return true;
}

void MainWindow::update_tracking_sources() {
  QStringList sources;
  if (replay_) sources << QString::fromStdString(replay_name_);
  if (spacemouse_) {
    sources << (spacemouse_->connected()
                    ? QString("SpaceMouse %1 (drives the %2)")
                          .arg(QString::fromStdString(spacemouse_->device_name()))
                          .arg(QString::fromStdString(spacemouse_->prop()))
                    : QString("SpaceMouse: no device found (looking once a second)"));
  }
  if (aruco_) {
    const std::string error = aruco_->error();
    sources << QString::fromStdString(aruco_->name()) +
                   (!error.empty()    ? QString(" (stopped: %1)").arg(QString::fromStdString(error))
                    : aruco_->ended() ? QString(" (ended)")
                                      : QString());
  }
  if (!record_path_.empty()) sources << "recording to " + QString::fromStdString(record_path_);
  if (tracking_panel_) tracking_panel_->set_sources(sources);
  tracking_label_->setText(sources.isEmpty() ? QString() : "tracking: " + sources.join(", "));
}

void MainWindow::start_tracking_timer() {
  if (!tracking_timer_) {
    tracking_timer_ = new QTimer(this);
    tracking_timer_->setInterval(16);  // about 60 Hz: once per frame
    connect(tracking_timer_, &QTimer::timeout, this, &MainWindow::tracking_tick);
  }
  tracking_timer_->start();
}

bool MainWindow::replay_finished() const { return !replay_ || replay_->finished(); }

void MainWindow::tracking_tick() {
  const double now = vtk::TrackerBridge::now_s();
  if (replay_ && !replay_->finished()) {
    for (const auto& r : replay_->poll(now)) tracker_.publish(r.prop, r.pose, replay_name_);
  }
  if (spacemouse_) {
    const bool was_connected = spacemouse_->connected();
    const std::string prop = spacemouse_->prop();
    const tracking::Pose p = spacemouse_->poll(now);
    if (spacemouse_->connected()) tracker_.publish(spacemouse_->prop(), p, "SpaceMouse", now);
    if (was_connected != spacemouse_->connected() || prop != spacemouse_->prop()) {
      update_tracking_sources();
    }
  }
  apply_tracking();
  // The panel a few times a second: rates and latencies are read, not watched.
  if (++tracking_ticks_ % 15 == 0) {
    if (aruco_ && aruco_->ended()) update_tracking_sources();
    if (tracking_panel_) tracking_panel_->refresh();
  }
}

void MainWindow::set_prop_visible(int prop, bool visible) {
  model_->set_prop_visible(static_cast<app::PropId>(prop), visible);
}

void MainWindow::set_prop_transform(int prop, vtkTransform* transform) {
  for (auto& a : props_[static_cast<std::size_t>(prop)]) {
    if (a) a->SetUserTransform(transform);
  }
  // Only the polygons move: BSR's frame and every stage stay as they are.
  for (int i = 0; i < kViewCount; ++i) {
    if (view_visible(i)) windows_[i]->Render();
  }
}

}  // namespace bsr::gui
