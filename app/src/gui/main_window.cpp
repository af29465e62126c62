#include "main_window.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrent>

#include <vtkActor.h>
#include <vtkAnnotatedCubeActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPlaneWidget.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "aruco_config.hpp"
#include "aruco_thread.hpp"
#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/model_loader.hpp"
#include "bsr_vtk/plane_slice.hpp"
#include "bsr_vtk/side_by_side.hpp"
#include "substance_table.hpp"
#include "tracking_panel.hpp"
#include "vtkBSRImageActor.h"

namespace bsr::gui {

namespace {

using Clock = std::chrono::steady_clock;

// Exact comparison: a camera that did not move gives the same view bit for bit, and then
// BSR must not re-project (moving the plane or an opacity only recomposites).
bool same_view(const View& a, const View& b) {
  return a.rotation == b.rotation && a.pixel_mm == b.pixel_mm && a.width == b.width &&
         a.height == b.height && a.pan_px == b.pan_px;
}

const char* const kViewNames[MainWindow::kViewCount] = {"BSR", "VTK ray cast", "VTK surfaces"};

// L/R/A/P/S/I on the faces of a cube, in the LPS world every reader converts to: +x is the
// patient's left, +y posterior, +z superior.
vtkSmartPointer<vtkAnnotatedCubeActor> orientation_cube() {
  auto cube = vtkSmartPointer<vtkAnnotatedCubeActor>::New();
  cube->SetXPlusFaceText("L");
  cube->SetXMinusFaceText("R");
  cube->SetYPlusFaceText("P");
  cube->SetYMinusFaceText("A");
  cube->SetZPlusFaceText("S");
  cube->SetZMinusFaceText("I");
  cube->SetFaceTextScale(0.6);
  cube->GetCubeProperty()->SetColor(0.25, 0.3, 0.4);
  return cube;
}

std::vector<std::size_t> voxel_counts(const Volume& v, const std::vector<Substance>& subs) {
  std::vector<std::size_t> histogram(65536, 0);
  for (std::uint16_t l : v.labels) ++histogram[l];
  std::vector<std::size_t> out;
  out.reserve(subs.size());
  for (const auto& s : subs) out.push_back(histogram[s.label]);
  return out;
}

}  // namespace

void prepare(SceneInput& input) {
  if (!input.bsr) {
    input.bsr = std::make_shared<bsr::Renderer>(input.volume, input.substances);
    // Stage 1 (surface voxels, normals, face masks) runs here rather than at the first frame.
    for (std::size_t i = 0; i < input.substances.size(); ++i) input.bsr->surface_voxel_count(i);
  }
  if (!input.raycast_view) {
    vtk::VtkViewOptions ro;
    ro.method = input.raycast;
    ro.adaptive_sampling = true;
    input.raycast_view = std::make_shared<vtk::VtkView>(input.volume, input.substances, ro);
  }
  if (!input.surface_view) {
    vtk::VtkViewOptions so;
    so.method = vtk::VtkMethod::Surface;
    input.surface_view = std::make_shared<vtk::VtkView>(input.volume, input.substances, so);
  }
}

MainWindow::MainWindow(SceneInput input, QWidget* parent)
    : QMainWindow(parent), input_(std::move(input)) {
  if (!input_.volume) throw Error("viewer: no volume");
  setWindowTitle(QString("bsr-viewer - ") + QString::fromStdString(input_.title));
  prepare(input_);
  normalise_ = input_.volume->intensity_normalisation();
  bsr_ = input_.bsr;
  raycast_ = input_.raycast_view;
  surface_ = input_.surface_view;
  camera_ = vtkSmartPointer<vtkCamera>::New();
  vtk::apply_view(camera_, *input_.volume,
                  View::anterior(512, 512, 2.0 * input_.volume->bounding_radius_mm() / 512.0)
                      .orbited(30.0, 20.0));
  build_views();
  build_props();
  build_menus();
  build_toolbar();
  // A coronal plane through the centre, larger than the volume: the first cut a user sees.
  const glm::dvec3 c = input_.volume->center_world();
  const double r = input_.volume->bounding_radius_mm();
  set_plane(c + glm::dvec3(-r, 0, -r), c + glm::dvec3(r, 0, -r), c + glm::dvec3(-r, 0, r));
  setAcceptDrops(true);
  resize(1500, 900);
}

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

void MainWindow::build_views() {
  auto* splitter = new QSplitter(Qt::Horizontal);
  vtkRenderer* renderers[kViewCount];
  bsr_renderer_ = vtkSmartPointer<vtkRenderer>::New();
  bsr_actor_ = vtkSmartPointer<vtkBSRImageActor>::New();
  double bounds[6];
  vtk::world_bounds(*input_.volume, bounds);
  bsr_actor_->SetVolumeBounds(bounds);
  bsr_renderer_->AddViewProp(bsr_actor_);
  renderers[kBsr] = bsr_renderer_;
  renderers[kRaycast] = raycast_->renderer();
  renderers[kSurface] = surface_->renderer();
  auto camera_observer = vtkSmartPointer<vtkCallbackCommand>::New();
  camera_observer->SetClientData(this);
  camera_observer->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<MainWindow*>(self)->on_camera_modified();
  });
  camera_->AddObserver(vtkCommand::ModifiedEvent, camera_observer);
  for (int i = 0; i < kViewCount; ++i) {
    auto* pane = new QWidget;
    auto* layout = new QVBoxLayout(pane);
    layout->setContentsMargins(2, 2, 2, 2);
    captions_[i] = new QLabel(kViewNames[i]);
    // Text that changes every frame must not resize the window (a resized view is a new view
    // for BSR): clipped where the pane is narrow, whole in the tooltip.
    captions_[i]->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    layout->addWidget(captions_[i]);
    widgets_[i] = new QVTKOpenGLNativeWidget;
    windows_[i] = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    widgets_[i]->setRenderWindow(windows_[i]);
    renderers[i]->SetActiveCamera(camera_);
    renderers[i]->SetBackground(0, 0, 0);
    windows_[i]->AddRenderer(renderers[i]);
    auto style = vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New();
    windows_[i]->GetInteractor()->SetInteractorStyle(style);
    layout->addWidget(widgets_[i], 1);
    panes_[i] = pane;
    splitter->addWidget(pane);
    splitter->setStretchFactor(i, 1);

    planes_[i] = vtkSmartPointer<vtkPlaneWidget>::New();
    planes_[i]->SetInteractor(windows_[i]->GetInteractor());
    planes_[i]->SetRepresentationToOutline();
    planes_[i]->SetHandleSize(0.01);
    planes_[i]->PlaceWidget(bounds);
    auto plane_observer = vtkSmartPointer<vtkCallbackCommand>::New();
    plane_observer->SetClientData(this);
    plane_observer->SetCallback([](vtkObject* caller, unsigned long event, void* self, void*) {
      auto* w = static_cast<MainWindow*>(self);
      for (int k = 0; k < kViewCount; ++k) {
        if (w->planes_[k] == caller) {
          w->on_plane_moved(k, event == vtkCommand::EndInteractionEvent);
        }
      }
    });
    planes_[i]->AddObserver(vtkCommand::InteractionEvent, plane_observer);
    planes_[i]->AddObserver(vtkCommand::EndInteractionEvent, plane_observer);

    markers_[i] = vtkSmartPointer<vtkOrientationMarkerWidget>::New();
    markers_[i]->SetOrientationMarker(orientation_cube());
    markers_[i]->SetInteractor(windows_[i]->GetInteractor());
    markers_[i]->SetViewport(0.0, 0.0, 0.18, 0.18);
  }
  // BSR renders just before its window does, from the camera the window is about to use.
  auto start = vtkSmartPointer<vtkCallbackCommand>::New();
  start->SetClientData(this);
  start->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<MainWindow*>(self)->update_bsr_if_needed();
  });
  windows_[kBsr]->AddObserver(vtkCommand::StartEvent, start);

  auto* central = new QWidget;
  auto* v = new QVBoxLayout(central);
  v->addWidget(splitter, 1);
  stages_label_ = new QLabel;
  stages_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  v->addWidget(stages_label_);
  setCentralWidget(central);

  // Pointing at the BSR view says what is there.
  auto move = vtkSmartPointer<vtkCallbackCommand>::New();
  move->SetClientData(this);
  move->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<MainWindow*>(self)->on_mouse_move();
  });
  windows_[kBsr]->GetInteractor()->AddObserver(vtkCommand::MouseMoveEvent, move);

  slice_label_ = new QLabel;
  slice_label_->setAlignment(Qt::AlignCenter);
  slice_label_->setMinimumSize(256, 256);
  // The pixmap is scaled to the label, so the label must not size itself by the pixmap: that
  // loop re-lays the window out and resizes the views (a new view for BSR).
  slice_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  auto* slice_dock = new QDockWidget("Slice on the plane");
  slice_dock->setWidget(slice_label_);
  addDockWidget(Qt::RightDockWidgetArea, slice_dock);

  table_ = new SubstanceTable(input_.substances, voxel_counts(*input_.volume, input_.substances));
  auto* dock = new QDockWidget("Substances (Table 1)");
  dock->setWidget(table_);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  connect(table_, &SubstanceTable::substanceEdited, this,
          [this](int row, const Substance& s) { set_substance(static_cast<std::size_t>(row), s); });
  connect(table_, &SubstanceTable::editRefused, this,
          [this](const QString& why) { statusBar()->showMessage(why, 8000); });

  // Made now, not when a source starts: a widget added later re-lays the window out, and a
  // resized view is a new view for BSR. Never wider than the window has room for.
  tracking_label_ = new QLabel;
  tracking_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  statusBar()->addPermanentWidget(tracking_label_, 1);
  tracking_panel_ = new TrackingPanel(tracker_);
  auto* tracking_dock = new QDockWidget("Tracking");
  tracking_dock->setObjectName("tracking_dock");
  tracking_dock->setWidget(tracking_panel_);
  addDockWidget(Qt::BottomDockWidgetArea, tracking_dock);
  tabifyDockWidget(dock, tracking_dock);
  dock->raise();
  connect(tracking_panel_, &TrackingPanel::calibrateRequested, this,
          [this](const QString& prop) { calibrate_prop(prop.toStdString()); });
  connect(tracking_panel_, &TrackingPanel::clearCalibrationRequested, this,
          [this](const QString& prop) {
            tracker_.clear_calibration(prop.toStdString());
            tracking_panel_->refresh();
          });
}

void MainWindow::build_props() {
  const char* const files[kPropCount] = {"stereotactic_frame.vtp", "wand.vtp"};
  const double colours[kPropCount][3] = {{0.6, 0.65, 0.75}, {0.2, 0.85, 0.3}};
  const Volume& v = *input_.volume;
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
      statusBar()->showMessage(e.what(), 8000);  // the viewer works without its props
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
      actor->SetVisibility(p == kWand ? 1 : 0);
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
  const Volume& v = *input_.volume;
  const glm::dvec3 c = v.center_world();
  bool moved_widgets = false;
  for (const auto& u : updates) {
    if (!u.transform) continue;  // stale or lost: the prop holds still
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
  statusBar()->showMessage(
      QString("recorded %1 poses to %2").arg(log.records.size()).arg(QString::fromStdString(path)),
      8000);
  update_tracking_sources();
}

bool MainWindow::calibrate_prop(const std::string& prop) {
  try {
    tracker_.calibrate_to_reference(prop);
  } catch (const Error& e) {
    statusBar()->showMessage(e.what(), 8000);
    return false;
  }
  statusBar()->showMessage(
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
  for (auto& a : props_[static_cast<std::size_t>(prop)]) {
    if (a) a->SetVisibility(visible ? 1 : 0);
  }
  render_all();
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

void MainWindow::build_toolbar() {
  QToolBar* bar = addToolBar("VTK views");
  bar->addWidget(new QLabel(" ray cast: "));
  auto* mapper = new QComboBox;
  mapper->addItems({"CPU (fixed point)", "GPU"});
  mapper->setCurrentIndex(raycast_->options().method == vtk::VtkMethod::RaycastGpu ? 1 : 0);
  bar->addWidget(mapper);
  auto* blend = new QComboBox;
  blend->addItems({"labels", "composite", "mip", "average"});
  if (!input_.volume->has_intensity()) {
    for (int i = 1; i < 4; ++i) {
      qobject_cast<QStandardItemModel*>(blend->model())->item(i)->setEnabled(false);
    }
  }
  bar->addWidget(blend);
  bar->addWidget(new QLabel(" step (voxels) "));
  auto* step = new QDoubleSpinBox;
  step->setRange(0.1, 4.0);
  step->setSingleStep(0.25);
  step->setValue(raycast_->options().sample_distance_voxels);
  bar->addWidget(step);
  auto* interpolation = new QComboBox;
  interpolation->addItems({"nearest", "linear"});
  bar->addWidget(interpolation);
  bar->addSeparator();
  bar->addWidget(new QLabel(" surfaces: "));
  auto* algorithm = new QComboBox;
  algorithm->addItems({"discrete flying edges", "discrete marching cubes"});
  bar->addWidget(algorithm);
  bar->addWidget(new QLabel(" smoothing "));
  auto* smoothing = new QSpinBox;
  smoothing->setRange(0, 200);
  smoothing->setSingleStep(10);
  bar->addWidget(smoothing);

  auto raycast_changed = [this, mapper, blend, step, interpolation] {
    vtk::VtkViewOptions o = raycast_->options();
    o.method =
        mapper->currentIndex() == 1 ? vtk::VtkMethod::RaycastGpu : vtk::VtkMethod::RaycastCpu;
    o.blend = vtk::parse_blend(blend->currentText().toStdString());
    o.sample_distance_voxels = step->value();
    o.linear_interpolation = interpolation->currentIndex() == 1;
    set_vtk_options(kRaycast, o);
  };
  connect(mapper, QOverload<int>::of(&QComboBox::currentIndexChanged), this, raycast_changed);
  connect(blend, QOverload<int>::of(&QComboBox::currentIndexChanged), this, raycast_changed);
  connect(step, &QDoubleSpinBox::editingFinished, this, raycast_changed);
  connect(interpolation, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          raycast_changed);
  auto surface_changed = [this, algorithm, smoothing] {
    vtk::VtkViewOptions o = surface_->options();
    o.marching_cubes = algorithm->currentIndex() == 1;
    o.smoothing_iterations = smoothing->value();
    set_vtk_options(kSurface, o);
  };
  connect(algorithm, QOverload<int>::of(&QComboBox::currentIndexChanged), this, surface_changed);
  connect(smoothing, &QSpinBox::editingFinished, this, surface_changed);
}

const vtk::VtkViewOptions& MainWindow::vtk_options(int view) const {
  if (view == kRaycast) return raycast_->options();
  if (view == kSurface) return surface_->options();
  throw Error("viewer: view " + std::to_string(view) + " is not a VTK view");
}

void MainWindow::set_vtk_options(int view, const vtk::VtkViewOptions& options) {
  if (view != kRaycast && view != kSurface) {
    throw Error("viewer: view " + std::to_string(view) + " is not a VTK view");
  }
  ++rebuilds_pending_[view];
  // Only the newest request lands: an older rebuild finishing later is dropped.
  const int generation = ++rebuild_generation_[view];
  captions_[view]->setText(QString("%1  (rebuilding ...)").arg(kViewNames[view]));
  auto volume = input_.volume;
  auto substances = bsr_->substances();
  auto* watcher = new QFutureWatcher<std::shared_ptr<vtk::VtkView>>(this);
  connect(watcher, &QFutureWatcher<std::shared_ptr<vtk::VtkView>>::finished, this,
          [this, watcher, view, generation] {
            --rebuilds_pending_[view];
            try {
              if (generation == rebuild_generation_[view]) swap_view(view, watcher->result());
            } catch (const std::exception& e) {
              statusBar()->showMessage(e.what(), 8000);
              update_status();
            }
            watcher->deleteLater();
          });
  watcher->setFuture(QtConcurrent::run([volume, substances, options] {
    return std::make_shared<vtk::VtkView>(volume, substances, options);
  }));
}

void MainWindow::wait_for_views() {
  while (rebuilds_pending_[kRaycast] > 0 || rebuilds_pending_[kSurface] > 0) {
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
  }
}

void MainWindow::swap_view(int view, std::shared_ptr<vtk::VtkView> next) {
  std::shared_ptr<vtk::VtkView>& slot = view == kRaycast ? raycast_ : surface_;
  windows_[view]->RemoveRenderer(slot->renderer());
  slot = std::move(next);
  // Edits made while it was being built.
  for (std::size_t i = 0; i < bsr_->substances().size(); ++i) {
    slot->set_substance(i, bsr_->substances()[i]);
  }
  vtkRenderer* r = slot->renderer();
  r->SetActiveCamera(camera_);
  r->SetBackground(0, 0, 0);
  windows_[view]->AddRenderer(r);
  for (auto& prop : props_) {
    if (prop[static_cast<std::size_t>(view)]) r->AddActor(prop[static_cast<std::size_t>(view)]);
  }
  // The plane widget draws in its window's renderer: re-enabling moves it to the new one.
  if (widgets_enabled_ && clip_enabled_) {
    planes_[view]->SetCurrentRenderer(r);
    planes_[view]->Off();
    planes_[view]->On();
  }
  apply_clip();
  render_all();
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open label map...");
  open->setShortcut(QKeySequence::Open);
  connect(open, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Open a label map", QString(),
        "Volumes (*.nrrd *.nhdr *.seg.nrrd *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)");
    if (f.isEmpty()) return;
    app::SceneOptions o;
    o.files = {f.toStdString()};
    emit openRequested(o);
  });
  QAction* open_intensity = file->addAction("Open &intensity image (substances by threshold)...");
  connect(open_intensity, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Open an intensity image", QString(),
        "Volumes (*.nrrd *.nhdr *.vtk *.vti *.mha *.mhd *.nii *.nii.gz);;All files (*)");
    if (f.isEmpty()) return;
    app::SceneOptions o;
    o.intensity = f.toStdString();
    emit openRequested(o);
  });
  file->addSeparator();
  QAction* load = file->addAction("Open &session...");
  connect(load, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open a session", QString(),
                                                   "Sessions (*.json);;All files (*)");
    if (!f.isEmpty()) emit sessionOpenRequested(f);
  });
  QAction* save = file->addAction("&Save session...");
  save->setShortcut(QKeySequence::Save);
  connect(save, &QAction::triggered, this, [this] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Save the session", "session.json", "Sessions (*.json)");
    if (f.isEmpty()) return;
    try {
      app::save_session(session(), f.toStdString());
      statusBar()->showMessage("saved " + f, 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "bsr-viewer", e.what());
    }
  });
  for (int i = 0; i < kViewCount; ++i) {
    QAction* one = file->addAction(QString("Screenshot of the %1 view...").arg(kViewNames[i]));
    connect(one, &QAction::triggered, this, [this, i] {
      const QString f =
          QFileDialog::getSaveFileName(this, "Save a screenshot", "view.png", "PNG images (*.png)");
      if (f.isEmpty()) return;
      try {
        save_screenshot(f.toStdString(), i);
        statusBar()->showMessage("saved " + f, 5000);
      } catch (const std::exception& e) {
        QMessageBox::warning(this, "bsr-viewer", e.what());
      }
    });
  }
  QAction* shot = file->addAction("Screens&hot of the views...");
  connect(shot, &QAction::triggered, this, [this] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Save a screenshot", "views.png", "PNG images (*.png)");
    if (f.isEmpty()) return;
    try {
      save_screenshot(f.toStdString());
      statusBar()->showMessage("saved " + f, 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "bsr-viewer", e.what());
    }
  });
  file->addSeparator();
  QAction* quit = file->addAction("&Quit");
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, [this] { close(); });
  QMenu* presets = menuBar()->addMenu("&Presets");
  const QDir dir(QString(BSR_RESOURCE_DIR) + "/presets");
  for (const QString& name : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
    const std::string path = dir.filePath(name).toStdString();
    QString title = name;
    try {
      title = QString::fromStdString(app::load_preset(path).name);
    } catch (const std::exception&) {
      // listed by its file name; loading it says what is wrong
    }
    QAction* a = presets->addAction(title);
    connect(a, &QAction::triggered, this, [this, path] {
      try {
        const std::size_t n = apply_preset(app::load_preset(path));
        statusBar()->showMessage(QString("preset matched %1 substances").arg(n), 5000);
      } catch (const std::exception& e) {
        QMessageBox::warning(this, "bsr-viewer", e.what());
      }
    });
  }
  presets->addSeparator();
  QAction* load_preset = presets->addAction("Load preset...");
  connect(load_preset, &QAction::triggered, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Load a preset", QString(BSR_RESOURCE_DIR) + "/presets", "Presets (*.json)");
    if (f.isEmpty()) return;
    try {
      const std::size_t n = apply_preset(app::load_preset(f.toStdString()));
      statusBar()->showMessage(QString("preset matched %1 substances").arg(n), 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "bsr-viewer", e.what());
    }
  });
  QAction* save_preset = presets->addAction("Save substances as preset...");
  connect(save_preset, &QAction::triggered, this, [this] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Save a preset", "preset.json", "Presets (*.json)");
    if (f.isEmpty()) return;
    try {
      app::save_preset(app::preset_from(QFileInfo(f).baseName().toStdString(), bsr_->substances()),
                       f.toStdString());
      statusBar()->showMessage("saved " + f, 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "bsr-viewer", e.what());
    }
  });
  QMenu* view = menuBar()->addMenu("&View");
  for (int i = 0; i < kViewCount; ++i) {
    QAction* a = view->addAction(kViewNames[i]);
    a->setCheckable(true);
    a->setChecked(true);
    connect(a, &QAction::toggled, this, [this, i](bool on) { set_view_visible(i, on); });
  }
  const char* const prop_names[kPropCount] = {"Stereotactic frame", "Wand"};
  for (int p = 0; p < kPropCount; ++p) {
    QAction* a = view->addAction(prop_names[p]);
    a->setCheckable(true);
    a->setChecked(p == kWand);
    connect(a, &QAction::toggled, this, [this, p](bool on) { set_prop_visible(p, on); });
  }
  QAction* clip = view->addAction("Clip plane");
  clip->setCheckable(true);
  clip->setChecked(true);
  connect(clip, &QAction::toggled, this, [this](bool on) { set_clip_enabled(on); });

  QMenu* tracking = menuBar()->addMenu("&Tracking");
  auto guarded = [this](auto&& start) {
    try {
      start();
    } catch (const std::exception& e) {
      QMessageBox::warning(this, "bsr-viewer", e.what());
    }
  };
  connect(tracking->addAction("Drive the props with a SpaceMouse"), &QAction::triggered, this,
          [this, guarded] { guarded([this] { start_spacemouse(); }); });
  connect(tracking->addAction("ArUco markers (camera or video)..."), &QAction::triggered, this,
          [this, guarded] {
            const QString f = QFileDialog::getOpenFileName(this, "ArUco configuration",
                                                           QString(BSR_RESOURCE_DIR) + "/tracking",
                                                           "ArUco configuration (*.json)");
            if (!f.isEmpty()) guarded([&] { start_aruco(f.toStdString()); });
          });
  connect(tracking->addAction("Replay a pose log..."), &QAction::triggered, this, [this, guarded] {
    const QString f = QFileDialog::getOpenFileName(
        this, "Pose log", QString(BSR_RESOURCE_DIR) + "/poses", "Pose logs (*.csv)");
    if (!f.isEmpty()) guarded([&] { start_replay(f.toStdString()); });
  });
  QAction* record = tracking->addAction("Record poses...");
  QAction* stop = tracking->addAction("Stop recording");
  connect(record, &QAction::triggered, this, [this, guarded] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Record poses to", "poses.csv", "Pose logs (*.csv)");
    if (!f.isEmpty()) guarded([&] { start_recording(f.toStdString()); });
  });
  connect(stop, &QAction::triggered, this,
          [this, guarded] { guarded([this] { stop_recording(); }); });
}

void MainWindow::on_camera_modified() {
  bsr_dirty_ = true;
  schedule_render();
}

void MainWindow::schedule_render() {
  if (render_pending_) return;
  render_pending_ = true;
  // Coalesced: one render of every view per burst of camera changes.
  QTimer::singleShot(0, this, [this] {
    render_pending_ = false;
    render_all();
  });
}

void MainWindow::update_bsr_if_needed() {
  if (!view_visible(kBsr)) return;
  int* size = windows_[kBsr]->GetSize();
  if (size[0] <= 0 || size[1] <= 0) return;
  const auto t0 = Clock::now();
  const View view = vtk::view_from_camera(camera_, *input_.volume, size[0], size[1]);
  if (!same_view(view, bsr_->view())) bsr_->set_view(view);
  const Stats before = bsr_->stats();
  frame_ = &bsr_->render();
  const Stats& after = bsr_->stats();
  for (std::size_t s = 0; s < kStageCount; ++s) {
    stage_delta_.stages[s].runs = after.stages[s].runs - before.stages[s].runs;
    stage_delta_.stages[s].total_ms = after.stages[s].total_ms - before.stages[s].total_ms;
  }
  // Only a new frame is uploaded again (the window also renders for widget hovers).
  if (after.frames != before.frames) bsr_actor_->SetFrame(frame_, camera_->GetDistance());
  frame_ms_[kBsr] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  bsr_dirty_ = false;
}

void MainWindow::enable_widgets() {
  // VTK widgets need an initialised interactor, which QVTKOpenGLNativeWidget has once shown.
  if (widgets_enabled_) return;
  for (int i = 0; i < kViewCount; ++i) {
    if (!windows_[i]->GetInteractor()->GetInitialized()) return;
  }
  for (int i = 0; i < kViewCount; ++i) {
    markers_[i]->SetEnabled(1);
    markers_[i]->InteractiveOff();
    planes_[i]->SetEnabled(clip_enabled_ ? 1 : 0);
  }
  widgets_enabled_ = true;
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  auto* splitter = static_cast<QSplitter*>(panes_[0]->parentWidget());
  const int w = splitter->width() / kViewCount;
  splitter->setSizes({w, w, w});
}

void MainWindow::render_all() {
  enable_widgets();
  raycast_->follow_camera();
  surface_->follow_camera();
  if (view_visible(kRaycast)) raycast_->prepare_frame();
  if (view_visible(kSurface)) surface_->prepare_frame();
  for (int i = 0; i < kViewCount; ++i) {
    if (!view_visible(i)) continue;  // a hidden view does no work at all
    const auto t0 = Clock::now();
    if (i == kBsr) bsr_dirty_ = true;
    windows_[i]->Render();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (i != kBsr) frame_ms_[i] = ms;
  }
  update_status();
}

void MainWindow::update_status() {
  for (int i = 0; i < kViewCount; ++i) {
    QString text = QString("%1  %2 ms").arg(kViewNames[i]).arg(frame_ms_[i], 0, 'f', 1);
    if (i == kRaycast && raycast_->clip_ignores_permeability()) {
      text += "  (one volume: the plane cuts non-permeable substances too)";
    }
    captions_[i]->setText(text);
    captions_[i]->setToolTip(text);
  }
  QString stages = "BSR stages (last frame):";
  for (std::size_t s = 0; s < kStageCount; ++s) {
    stages += QString("  %1 %2x %3 ms")
                  .arg(to_string(static_cast<Stage>(s)))
                  .arg(stage_delta_.stages[s].runs)
                  .arg(stage_delta_.stages[s].total_ms, 0, 'f', 2);
  }
  stages_label_->setText(stages);
  stages_label_->setToolTip(stages);
}

void MainWindow::set_plane(const glm::dvec3& origin, const glm::dvec3& point1,
                           const glm::dvec3& point2) {
  syncing_plane_ = true;
  for (auto& p : planes_) {
    p->SetOrigin(origin.x, origin.y, origin.z);
    p->SetPoint1(point1.x, point1.y, point1.z);
    p->SetPoint2(point2.x, point2.y, point2.z);
    p->UpdatePlacement();
  }
  syncing_plane_ = false;
  apply_clip();
  update_slice();
}

void MainWindow::update_slice() {
  double o[3], p1[3], p2[3];
  planes_[0]->GetOrigin(o);
  planes_[0]->GetPoint1(p1);
  planes_[0]->GetPoint2(p2);
  try {
    slice_ = vtk::plane_slice(*input_.volume, normalise_, bsr_->substances(), {o[0], o[1], o[2]},
                              {p1[0], p1[1], p1[2]}, {p2[0], p2[1], p2[2]}, 384);
  } catch (const Error& e) {
    statusBar()->showMessage(e.what(), 5000);
    return;
  }
  QImage image(slice_.rgba.data(), slice_.width, slice_.height, slice_.width * 4,
               QImage::Format_RGBA8888);
  slice_label_->setPixmap(
      QPixmap::fromImage(image.copy())
          .scaled(slice_label_->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

QString MainWindow::describe_pixel(int x, int y) const {
  if (!frame_) return {};
  const Frame& f = *frame_;
  if (x < 0 || y < 0 || x >= f.width || y >= f.height) return {};
  const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
  const std::int32_t s = f.substance[i];
  const std::int64_t voxel = f.voxel[i];
  if (s < 0 || voxel < 0) return {};
  const Volume& v = *input_.volume;
  const std::int64_t vi = voxel % v.dims[0];
  const std::int64_t vj = (voxel / v.dims[0]) % v.dims[1];
  const std::int64_t vk = voxel / (v.dims[0] * v.dims[1]);
  const glm::dvec3 p = v.index_to_world(glm::dvec3(vi, vj, vk));
  const Substance& sub = bsr_->substances()[static_cast<std::size_t>(s)];
  QString text = QString("%1 (label %2)  voxel %3 %4 %5  at %6, %7, %8 mm (LPS)")
                     .arg(QString::fromStdString(sub.name))
                     .arg(sub.label)
                     .arg(vi)
                     .arg(vj)
                     .arg(vk)
                     .arg(p.x, 0, 'f', 1)
                     .arg(p.y, 0, 'f', 1)
                     .arg(p.z, 0, 'f', 1);
  if (v.has_intensity()) {
    text += QString("  intensity %1")
                .arg(static_cast<double>(v.intensity[static_cast<std::size_t>(voxel)]));
  }
  return text;
}

void MainWindow::on_mouse_move() {
  int pos[2];
  windows_[kBsr]->GetInteractor()->GetEventPosition(pos);
  int* size = windows_[kBsr]->GetSize();
  if (!frame_ || frame_->width != size[0] || frame_->height != size[1])
    return;                                                           // a frame of another size
  const QString text = describe_pixel(pos[0], size[1] - 1 - pos[1]);  // VTK's y is up
  if (!text.isEmpty()) statusBar()->showMessage(text);
}

// While the plane is dragged BSR follows every step (only its clip and compositing run) and
// the VTK views get the new clip plane without their cap, rendered at most every 150 ms: on
// llvmpipe a VTK frame takes 100-500 ms and would hold BSR back. On release every view gets
// the cap and renders.
void MainWindow::on_plane_moved(int source, bool released) {
  if (syncing_plane_) return;
  double o[3], p1[3], p2[3];
  planes_[source]->GetOrigin(o);
  planes_[source]->GetPoint1(p1);
  planes_[source]->GetPoint2(p2);
  syncing_plane_ = true;
  for (auto& p : planes_) {
    p->SetOrigin(o);
    p->SetPoint1(p1);
    p->SetPoint2(p2);
    p->UpdatePlacement();
  }
  syncing_plane_ = false;
  apply_clip(released);
  update_slice();
  if (released) {
    render_all();
    return;
  }
  if (view_visible(kBsr)) {
    const auto t0 = Clock::now();
    bsr_dirty_ = true;
    windows_[kBsr]->Render();
    frame_ms_[kBsr] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    update_status();
  }
  if (!vtk_render_pending_) {
    vtk_render_pending_ = true;
    QTimer::singleShot(150, this, [this] {
      vtk_render_pending_ = false;
      raycast_->follow_camera();
      surface_->follow_camera();
      for (int i : {kRaycast, kSurface}) {
        if (view_visible(i)) (i == kRaycast ? raycast_ : surface_)->prepare_frame();
        if (!view_visible(i)) continue;
        const auto t0 = Clock::now();
        windows_[i]->Render();
        frame_ms_[i] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      }
      update_status();
    });
  }
}

void MainWindow::apply_clip(bool with_caps) {
  std::optional<ClipPolygon> clip;
  if (clip_enabled_) {
    double o[3], p1[3], p2[3];
    planes_[0]->GetOrigin(o);
    planes_[0]->GetPoint1(p1);
    planes_[0]->GetPoint2(p2);
    clip = ClipPolygon::from_plane_widget({o[0], o[1], o[2]}, {p1[0], p1[1], p1[2]},
                                          {p2[0], p2[1], p2[2]});
  }
  bsr_->set_clip(clip);
  if (view_visible(kRaycast)) raycast_->set_clip(clip, with_caps);
  if (view_visible(kSurface)) surface_->set_clip(clip, with_caps);
  bsr_dirty_ = true;
}

void MainWindow::set_clip_enabled(bool on) {
  clip_enabled_ = on;
  if (widgets_enabled_) {
    for (auto& p : planes_) p->SetEnabled(on ? 1 : 0);
  }
  apply_clip();
  render_all();
}

void MainWindow::set_substance(std::size_t index, const Substance& substance) {
  bsr_->set_substance(index, substance);
  raycast_->set_substance(index, substance);
  surface_->set_substance(index, substance);
  bsr_dirty_ = true;
  update_slice();
  // Coalesced: an edit applied to many selected rows renders once.
  schedule_render();
}

void MainWindow::set_view_visible(int view, bool visible) {
  panes_[view]->setVisible(visible);
  if (visible) {
    apply_clip();  // a hidden view skipped clip updates
    render_all();
  }
}

bool MainWindow::view_visible(int view) const { return !panes_[view]->isHidden(); }

const Frame& MainWindow::bsr_frame() const {
  static const Frame kNone;
  return frame_ ? *frame_ : kNone;
}
const Stats& MainWindow::bsr_stats() const { return bsr_->stats(); }
const bsr::Renderer& MainWindow::bsr_renderer() const { return *bsr_; }
vtkCamera* MainWindow::camera() const { return camera_; }
vtkPlaneWidget* MainWindow::plane_widget(int view) const { return planes_[view]; }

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
