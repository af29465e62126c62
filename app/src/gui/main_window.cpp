// MainWindow: the layout and the three views, the model's notices, the plane and the clip,
// the pointer readout. How the views render (scheduling, the camera, the VTK views' builds)
// is in main_window_render.cpp. Its menus and toolbar, documents (sessions, presets, screenshots)
// and tracking are in main_window_menus.cpp, main_window_documents.cpp and
// main_window_tracking.cpp.
#include "main_window.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QDockWidget>
#include <QLabel>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>

#include <vtkAnnotatedCubeActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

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
#include "vtkBSRInteractorStyle.h"
#include "vtkBSRPlaneWidget.h"

namespace bsr::gui {

namespace {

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
}

MainWindow::MainWindow(SceneInput input, QWidget* parent) : QMainWindow(parent) {
  if (!input.volume) throw Error("viewer: no volume");
  prepare(input);
  model_ = std::make_unique<app::SceneModel>(input.volume, std::move(input.substances),
                                             std::move(input.source), std::move(input.title),
                                             input.raycast);
  tracking_ = std::make_unique<app::TrackingController>(*model_);
  setWindowTitle(QString("bsr-viewer - ") + QString::fromStdString(model_->title()));
  const Volume& volume = model_->volume();
  normalise_ = volume.intensity_normalisation();
  bsr_ = input.bsr;
  camera_ = vtkSmartPointer<vtkCamera>::New();
  vtk::apply_view(
      camera_, volume,
      View::anterior(512, 512, 2.0 * volume.bounding_radius_mm() / 512.0).orbited(30.0, 20.0));
  build_views();
  build_props();
  build_menus();
  build_toolbar();
  model_listener_ = model_->subscribe([this](const app::Change& c) { on_model_changed(c); });
  // The VTK views are built on workers (a surface extraction or a volume mapper's set-up
  // takes seconds on a real head) and each appears when it is ready; until then its pane
  // shows an empty renderer on the same camera. BSR's picture does not wait for them.
  vtk_idle_timer_ = new QTimer(this);
  vtk_idle_timer_->setSingleShot(true);
  vtk_idle_timer_->setInterval(kVtkIdleMs);
  connect(vtk_idle_timer_, &QTimer::timeout, this, [this] { render_vtk_views(); });
  for (int v : {kRaycast, kSurface}) {
    std::shared_ptr<vtk::VtkView> given = v == kRaycast ? input.raycast_view : input.surface_view;
    if (given) {
      swap_view(v, std::move(given));
    } else {
      rebuild_view(v, model_->view_options(static_cast<app::ViewId>(v)));
    }
  }
  pull_camera();
  // The model's first plane: coronal through the centre, larger than the volume.
  show_plane(false);
  if (!input.warnings.empty()) {
    QStringList lines;
    for (const std::string& w : input.warnings) lines << QString::fromStdString(w);
    show_message("warning: " + lines.join("; "), 20000);
  }
  setAcceptDrops(true);
  resize(1500, 900);
}

void MainWindow::build_views() {
  auto* splitter = new QSplitter(Qt::Horizontal);
  vtkRenderer* renderers[kViewCount];
  bsr_renderer_ = vtkSmartPointer<vtkRenderer>::New();
  bsr_actor_ = vtkSmartPointer<vtkBSRImageActor>::New();
  double bounds[6];
  vtk::world_bounds(model_->volume(), bounds);
  // BSR renders itself from the camera as its window draws (vtkBSRImageActor.h); a view it
  // refuses is an ErrorEvent, shown in the status bar.
  bsr_actor_->SetBsrRenderer(bsr_);
  auto bsr_error = vtkSmartPointer<vtkCallbackCommand>::New();
  bsr_error->SetClientData(this);
  bsr_error->SetCallback([](vtkObject*, unsigned long, void* self, void* text) {
    static_cast<MainWindow*>(self)->show_message(
        QString("BSR: %1").arg(static_cast<const char*>(text)), 8000);
  });
  bsr_actor_->AddObserver(vtkCommand::ErrorEvent, bsr_error);
  bsr_renderer_->AddViewProp(bsr_actor_);
  renderers[kBsr] = bsr_renderer_;
  for (int v : {kRaycast, kSurface}) {
    placeholders_[v] = vtkSmartPointer<vtkRenderer>::New();
    renderers[v] = placeholders_[v];
  }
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
    styles_[i] = vtkSmartPointer<vtkBSRInteractorStyle>::New();
    windows_[i]->GetInteractor()->SetInteractorStyle(styles_[i]);
    auto fit = vtkSmartPointer<vtkCallbackCommand>::New();
    fit->SetClientData(this);
    fit->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      static_cast<MainWindow*>(self)->fit_camera();
    });
    styles_[i]->AddObserver(vtkBSRInteractorStyle::FitCameraEvent, fit);
    // A camera drag (rotate, pan, zoom, spin) is an interaction: BSR follows every step and
    // the VTK views wait for a pause or the release (schedule_render).
    auto interaction = vtkSmartPointer<vtkCallbackCommand>::New();
    interaction->SetClientData(this);
    interaction->SetCallback([](vtkObject*, unsigned long event, void* self, void*) {
      auto* w = static_cast<MainWindow*>(self);
      if (event == vtkCommand::StartInteractionEvent) {
        ++w->interactions_;
      } else if (w->interactions_ > 0) {
        --w->interactions_;
        w->schedule_render();  // the release: every view catches up
      }
    });
    styles_[i]->AddObserver(vtkCommand::StartInteractionEvent, interaction);
    styles_[i]->AddObserver(vtkCommand::EndInteractionEvent, interaction);
    layout->addWidget(widgets_[i], 1);
    panes_[i] = pane;
    splitter->addWidget(pane);
    splitter->setStretchFactor(i, 1);

    // The camera has every drag but those aimed at the plane's handles and arrows, or made
    // with Shift held (vtkBSRPlaneWidget.h).
    planes_[i] = vtkSmartPointer<vtkBSRPlaneWidget>::New();
    planes_[i]->SetInteractor(windows_[i]->GetInteractor());
    planes_[i]->SetRepresentationToOutline();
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
    markers_[i]->KeyPressActivationOff();  // its "i" would hide one view's cube alone
  }
  // Whoever rendered the BSR window (the window itself, or an interactor style during a
  // drag), its figures are taken once it is done.
  auto end = vtkSmartPointer<vtkCallbackCommand>::New();
  end->SetClientData(this);
  end->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<MainWindow*>(self)->take_bsr_work();
  });
  windows_[kBsr]->AddObserver(vtkCommand::EndEvent, end);

  auto* central = new QWidget;
  auto* v = new QVBoxLayout(central);
  v->addWidget(splitter, 1);
  // What is under the pointer, in a line of its own that is always there (the status bar's
  // messages come and go, and are for what the window did).
  readout_label_ = new QLabel("pointer: move over the BSR view");
  readout_label_->setObjectName("readout");
  readout_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  readout_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(readout_label_);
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

  table_ = new SubstanceTable(*model_, voxel_counts(model_->volume(), model_->substances()));
  auto* dock = new QDockWidget("Substances (Table 1)");
  dock->setWidget(table_);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  connect(table_, &SubstanceTable::substancesEdited, this,
          [this](const std::vector<std::size_t>& rows, const std::vector<Substance>& values) {
            try {
              model_->set_substances(rows, values);
            } catch (const Error& e) {
              table_->refresh_rows(rows);  // the model refused: the rows show what it holds
              show_message(e.what(), 8000);
            }
          });
  connect(table_, &SubstanceTable::editRefused, this,
          [this](const QString& why) { show_message(why, 8000); });

  // Made now, not when a source starts: a widget added later re-lays the window out, and a
  // resized view is a new view for BSR. It does not stretch (with stretch it took the whole
  // bar and left the messages no room) and is never wider than a third of the window; the
  // whole text is in its tooltip and in the Tracking panel.
  tracking_label_ = new QLabel;
  tracking_label_->setObjectName("tracking_status");
  tracking_label_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
  tracking_label_->setMaximumWidth(420);
  statusBar()->addPermanentWidget(tracking_label_, 0);
  tracking_panel_ = new TrackingPanel(tracking_->bridge());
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
            tracking_->bridge().clear_calibration(prop.toStdString());
            tracking_panel_->refresh();
          });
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
    // The view's renderer, not whichever the pointer last poked (the orientation cube's).
    planes_[i]->SetCurrentRenderer(view_renderer(i));
    planes_[i]->SetEnabled(model_->clip_enabled() ? 1 : 0);
  }
  widgets_enabled_ = true;
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  auto* splitter = static_cast<QSplitter*>(panes_[0]->parentWidget());
  const int w = splitter->width() / kViewCount;
  splitter->setSizes({w, w, w});
}

void MainWindow::set_plane(const glm::dvec3& origin, const glm::dvec3& point1,
                           const glm::dvec3& point2) {
  model_->set_plane({origin, point1, point2});
}

// The model's rectangle onto every plane widget, BSR's clip and the VTK views' clip planes.
void MainWindow::show_plane(bool dragging) {
  const app::PlaneRect& p = model_->plane();
  syncing_plane_ = true;
  for (auto& w : planes_) {
    w->SetOrigin(p.origin.x, p.origin.y, p.origin.z);
    w->SetPoint1(p.point1.x, p.point1.y, p.point1.z);
    w->SetPoint2(p.point2.x, p.point2.y, p.point2.z);
    w->UpdatePlacement();
  }
  syncing_plane_ = false;
  apply_clip(!dragging);
  update_slice();
}

void MainWindow::update_slice() {
  const app::PlaneRect& p = model_->plane();
  try {
    slice_ = vtk::plane_slice(model_->volume(), normalise_, model_->substances(), p.origin,
                              p.point1, p.point2, 384);
  } catch (const Error& e) {
    show_message(e.what());
    return;
  }
  QImage image(slice_.rgba.data(), slice_.width, slice_.height, slice_.width * 4,
               QImage::Format_RGBA8888);
  slice_label_->setPixmap(
      QPixmap::fromImage(image.copy())
          .scaled(slice_label_->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

QString MainWindow::describe_pixel(int x, int y) const {
  const Frame* frame = bsr_actor_->GetFrame();
  if (!frame) return {};
  const Frame& f = *frame;
  if (x < 0 || y < 0 || x >= f.width || y >= f.height) return {};
  const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
  const std::int32_t s = f.substance[i];
  const std::int64_t voxel = f.voxel[i];
  if (s < 0 || voxel < 0) return {};
  const Volume& v = model_->volume();
  const std::int64_t vi = voxel % v.dims[0];
  const std::int64_t vj = (voxel / v.dims[0]) % v.dims[1];
  const std::int64_t vk = voxel / (v.dims[0] * v.dims[1]);
  const glm::dvec3 p = v.index_to_world(glm::dvec3(vi, vj, vk));
  const Substance& sub = model_->substances()[static_cast<std::size_t>(s)];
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
  const Frame* frame = bsr_actor_->GetFrame();
  if (!frame || frame->width != size[0] || frame->height != size[1])
    return;                                                           // a frame of another size
  const QString text = describe_pixel(pos[0], size[1] - 1 - pos[1]);  // VTK's y is up
  readout_label_->setText(text.isEmpty() ? QString("pointer: background") : "pointer: " + text);
  readout_label_->setToolTip(readout_label_->text());
}

QString MainWindow::readout() const { return readout_label_->text(); }
QString MainWindow::caption(int view) const { return captions_[view]->text(); }
QString MainWindow::stage_line() const { return stages_label_->text(); }
vtkRenderWindow* MainWindow::render_window(int view) const { return windows_[view]; }
vtkRenderer* MainWindow::view_renderer(int view) const {
  if (view == kBsr) return bsr_renderer_.Get();
  return vtk_views_[view] ? vtk_views_[view]->renderer() : placeholders_[view].Get();
}

void MainWindow::show_message(const QString& text, int timeout_ms) {
  statusBar()->showMessage(text, timeout_ms);
}

void MainWindow::on_plane_moved(int source, bool released) {
  if (syncing_plane_) return;
  double o[3], p1[3], p2[3];
  planes_[source]->GetOrigin(o);
  planes_[source]->GetPoint1(p1);
  planes_[source]->GetPoint2(p2);
  try {
    model_->set_plane({{o[0], o[1], o[2]}, {p1[0], p1[1], p1[2]}, {p2[0], p2[1], p2[2]}},
                      !released);
  } catch (const Error& e) {
    show_message(e.what(), 8000);  // e.g. a corner dragged onto another: the widgets go back
    show_plane(false);
  }
}

void MainWindow::on_model_changed(const app::Change& change) {
  if (change.has(app::kSubstancesChanged)) {
    for (std::size_t i : change.substances) {
      const Substance& s = model_->substances()[i];
      bsr_->set_substance(i, s);
      for (auto& view : vtk_views_) {
        if (view) view->set_substance(i, s);
      }
    }
    table_->refresh_rows(change.substances);
    update_slice();
  }
  if (change.has(app::kViewsChanged)) {
    for (int i = 0; i < kViewCount; ++i) {
      const bool on = model_->view_visible(static_cast<app::ViewId>(i));
      panes_[i]->setVisible(on);
      if (view_actions_[i]) {
        const QSignalBlocker block(view_actions_[i]);
        view_actions_[i]->setChecked(on);
      }
    }
  }
  if (change.has(app::kClipChanged)) {
    if (widgets_enabled_) {
      for (auto& p : planes_) p->SetEnabled(model_->clip_enabled() ? 1 : 0);
    }
    if (clip_action_) {
      const QSignalBlocker block(clip_action_);
      clip_action_->setChecked(model_->clip_enabled());
    }
  }
  if (change.has(app::kPropsChanged)) show_props();
  if (change.has(app::kViewOptionsChanged)) {
    for (int v : {kRaycast, kSurface}) {
      if (change.view && static_cast<int>(*change.view) != v) continue;
      const vtk::VtkViewOptions& wanted = model_->view_options(static_cast<app::ViewId>(v));
      // A session that changes one view's options leaves the other view as it is.
      if (vtk_views_[v] && rebuilds_pending_[v] == 0 &&
          app::same_view_options(vtk_views_[v]->options(), wanted)) {
        continue;
      }
      rebuild_view(v, wanted);
    }
    show_view_options();
  }
  if (change.has(app::kCameraChanged) && !syncing_camera_) push_camera();
  if (change.has(app::kPlaneChanged) || change.has(app::kClipChanged) ||
      change.has(app::kViewsChanged)) {
    show_plane(change.dragging);
  }
  if (change.has(app::kPlaneChanged) && change.dragging) {
    render_drag_step();
    return;
  }
  // A camera pulled from VTK is rendered by whoever pulled it.
  if (change.what == app::kCameraChanged && syncing_camera_) return;
  schedule_render();
}

std::optional<ClipPolygon> MainWindow::model_clip() const {
  if (!model_->clip_enabled()) return std::nullopt;
  const app::PlaneRect& p = model_->plane();
  return ClipPolygon::from_plane_widget(p.origin, p.point1, p.point2);
}

void MainWindow::apply_clip(bool with_caps) {
  bsr_->set_clip(model_clip());
  apply_vtk_clip(with_caps);
}

void MainWindow::apply_vtk_clip(bool with_caps) {
  const std::optional<ClipPolygon> clip = model_clip();
  // A hidden view skips this; it takes the clip when it is shown again.
  for (int v : {kRaycast, kSurface}) {
    if (vtk_views_[v] && view_visible(v)) vtk_views_[v]->set_clip(clip, with_caps);
  }
  // A drag step leaves the caps off (building one costs a VTK view more than its frame);
  // whatever renders the VTK views next builds them (render_vtk_views).
  caps_stale_ = !with_caps && clip.has_value();
}

void MainWindow::set_clip_enabled(bool on) { model_->set_clip_enabled(on); }

void MainWindow::set_substance(std::size_t index, const Substance& substance) {
  model_->set_substance(index, substance);
}

void MainWindow::set_view_visible(int view, bool visible) {
  model_->set_view_visible(static_cast<app::ViewId>(view), visible);
  // Shown again: it renders now (a hidden view did no work and holds an old frame).
  if (visible) render_all();
}

bool MainWindow::view_visible(int view) const {
  return model_->view_visible(static_cast<app::ViewId>(view));
}

void MainWindow::set_plane_locked(bool locked) {
  plane_locked_ = locked;
  for (auto& p : planes_) p->SetLocked(locked);
  if (lock_action_) {
    const QSignalBlocker block(lock_action_);
    lock_action_->setChecked(locked);
  }
}

const Frame& MainWindow::bsr_frame() const {
  static const Frame kNone;
  const Frame* frame = bsr_actor_->GetFrame();
  return frame ? *frame : kNone;
}
const Stats& MainWindow::bsr_stats() const { return bsr_->stats(); }
const bsr::Renderer& MainWindow::bsr_renderer() const { return *bsr_; }
vtkCamera* MainWindow::camera() const { return camera_; }
vtkPlaneWidget* MainWindow::plane_widget(int view) const { return planes_[view]; }

}  // namespace bsr::gui
