// MainWindow: the layout, the three views and their rendering, the plane and the clip, the
// pointer readout. Its menus and toolbar, documents (sessions, presets, screenshots) and
// tracking are in main_window_menus.cpp, main_window_documents.cpp and main_window_tracking.cpp.
#include "main_window.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QDockWidget>
#include <QFutureWatcher>
#include <QLabel>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrent>

#include <vtkAnnotatedCubeActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPlaneWidget.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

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

}  // namespace bsr::gui
