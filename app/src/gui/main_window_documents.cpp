// MainWindow: what it reads and writes: dropped files, presets, sessions, screenshots.
#include "main_window.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QtConcurrent/QtConcurrent>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPlaneWidget.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "aruco_thread.hpp"
#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/side_by_side.hpp"
#include "substance_table.hpp"
#include "tracking_panel.hpp"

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
  std::vector<Substance> subs = bsr_->substances();
  const std::size_t matched = app::apply_preset(preset, subs);
  for (std::size_t i = 0; i < subs.size(); ++i) {
    bsr_->set_substance(i, subs[i]);
    raycast_->set_substance(i, subs[i]);
    surface_->set_substance(i, subs[i]);
  }
  table_->set_substances(subs);
  bsr_dirty_ = true;
  update_slice();
  render_all();
  return matched;
}

app::Session MainWindow::session() const {
  app::Session s;
  s.scene = input_.source;
  // Absolute paths, so the session opens from any working folder.
  for (auto& f : s.scene.files) f = std::filesystem::absolute(f).string();
  if (!s.scene.intensity.empty()) {
    s.scene.intensity = std::filesystem::absolute(s.scene.intensity).string();
  }
  if (!s.scene.colours.empty())
    s.scene.colours = std::filesystem::absolute(s.scene.colours).string();
  s.substances = bsr_->substances();
  double p[3], f[3], u[3];
  camera_->GetPosition(p);
  camera_->GetFocalPoint(f);
  camera_->GetViewUp(u);
  s.camera_position = {p[0], p[1], p[2]};
  s.camera_focal_point = {f[0], f[1], f[2]};
  s.camera_view_up = {u[0], u[1], u[2]};
  s.camera_parallel_scale = camera_->GetParallelScale();
  double o[3], p1[3], p2[3];
  planes_[0]->GetOrigin(o);
  planes_[0]->GetPoint1(p1);
  planes_[0]->GetPoint2(p2);
  s.plane_origin = {o[0], o[1], o[2]};
  s.plane_point1 = {p1[0], p1[1], p1[2]};
  s.plane_point2 = {p2[0], p2[1], p2[2]};
  s.clip_enabled = clip_enabled_;
  for (int i = 0; i < kViewCount; ++i)
    s.views_visible[static_cast<std::size_t>(i)] = view_visible(i);
  s.calibrations = tracker_.calibrations();
  return s;
}

void MainWindow::apply_session(const app::Session& s) {
  const auto& current = bsr_->substances();
  if (s.substances.size() != current.size()) {
    throw Error((s.source.empty() ? std::string("session") : s.source) + ": has " +
                std::to_string(s.substances.size()) + " substances, the scene loaded has " +
                std::to_string(current.size()));
  }
  for (std::size_t i = 0; i < current.size(); ++i) {
    if (s.substances[i].label != current[i].label) {
      throw Error((s.source.empty() ? std::string("session") : s.source) + ": substance " +
                  std::to_string(i) + " has label " + std::to_string(s.substances[i].label) +
                  ", the scene's has " + std::to_string(current[i].label));
    }
  }
  for (std::size_t i = 0; i < current.size(); ++i) {
    bsr_->set_substance(i, s.substances[i]);
    raycast_->set_substance(i, s.substances[i]);
    surface_->set_substance(i, s.substances[i]);
  }
  table_->set_substances(s.substances);
  // The session's calibrations replace the window's: a prop it does not calibrate has none.
  for (const auto& [prop, m] : tracker_.calibrations()) tracker_.clear_calibration(prop);
  for (const auto& [prop, m] : s.calibrations) tracker_.set_calibration(prop, m);
  if (tracking_panel_) tracking_panel_->refresh();
  camera_->SetPosition(s.camera_position.x, s.camera_position.y, s.camera_position.z);
  camera_->SetFocalPoint(s.camera_focal_point.x, s.camera_focal_point.y, s.camera_focal_point.z);
  camera_->SetViewUp(s.camera_view_up.x, s.camera_view_up.y, s.camera_view_up.z);
  camera_->SetParallelScale(s.camera_parallel_scale);
  clip_enabled_ = s.clip_enabled;
  set_plane(s.plane_origin, s.plane_point1, s.plane_point2);
  for (int i = 0; i < kViewCount; ++i) {
    panes_[i]->setVisible(s.views_visible[static_cast<std::size_t>(i)]);
  }
  if (widgets_enabled_) {
    for (auto& p : planes_) p->SetEnabled(clip_enabled_ ? 1 : 0);
  }
  apply_clip();
  render_all();
}

MainWindow::~MainWindow() {
  aruco_.reset();  // its thread publishes into tracker_: stop it first
  if (!record_path_.empty()) {
    try {
      stop_recording();
    } catch (const std::exception& e) {
      // A destructor must not throw; the user still has to hear that the log is not there.
      std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
    }
  }
  for (auto& p : planes_) {
    if (p) p->Off();
  }
  for (auto& m : markers_) {
    if (m) m->SetEnabled(0);
  }
}

void MainWindow::save_screenshot(const std::string& path, int only) {
  render_all();
  std::vector<Frame> frames;
  std::vector<std::string> captions;
  for (int i = 0; i < kViewCount; ++i) {
    if (!view_visible(i) || (only >= 0 && i != only)) continue;
    frames.push_back(vtk::read_window(windows_[i]));
    char caption[96];
    std::snprintf(caption, sizeof caption, "%s\n%.1f ms", kViewNames[i], frame_ms_[i]);
    captions.emplace_back(caption);
  }
  if (frames.empty()) throw Error("screenshot: no visible view to save");
  // Views of a splitter may differ in height by a pixel; crop to the smallest.
  int h = frames[0].height;
  for (const auto& f : frames) h = std::min(h, f.height);
  std::vector<const Frame*> ptrs;
  for (auto& f : frames) {
    f.rgba.resize(static_cast<std::size_t>(f.width) * h * 4);
    f.height = h;
    ptrs.push_back(&f);
  }
  vtk::write_png(vtk::side_by_side(ptrs, captions), path);
}

}  // namespace bsr::gui
