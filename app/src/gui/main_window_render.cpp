// MainWindow: how the views render. BSR at every step of a drag, the VTK views at a pause or
// the release (schedule_render); the shared camera between VTK and the scene model; the VTK
// views built on workers and swapped in when ready.
#include <QVTKOpenGLNativeWidget.h>
#include <QFutureWatcher>
#include <QLabel>
#include <QTimer>
#include <QtConcurrent/QtConcurrent>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkMath.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "main_window.hpp"
#include "vtkBSRImageActor.h"
#include "vtkBSRPlaneWidget.h"

namespace bsr::gui {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

const vtk::VtkViewOptions& MainWindow::vtk_options(int view) const {
  if (view != kRaycast && view != kSurface) {
    throw Error("viewer: view " + std::to_string(view) + " is not a VTK view");
  }
  // The view shown; until the first one lands, what it is being built with.
  return vtk_views_[view] ? vtk_views_[view]->options()
                          : model_->view_options(static_cast<app::ViewId>(view));
}

void MainWindow::set_vtk_options(int view, const vtk::VtkViewOptions& options) {
  if (view != kRaycast && view != kSurface) {
    throw Error("viewer: view " + std::to_string(view) + " is not a VTK view");
  }
  model_->set_view_options(static_cast<app::ViewId>(view), options);
}

void MainWindow::rebuild_view(int view, const vtk::VtkViewOptions& options) {
  ++rebuilds_pending_[view];
  // Only the newest request lands: an older rebuild finishing later is dropped.
  const int generation = ++rebuild_generation_[view];
  captions_[view]->setText(QString("%1  (%2 ...)")
                               .arg(kViewNames[view])
                               .arg(vtk_views_[view] ? "rebuilding" : "building"));
  auto volume = model_->shared_volume();
  auto substances = model_->substances();
  auto* watcher = new QFutureWatcher<std::shared_ptr<vtk::VtkView>>(this);
  connect(watcher, &QFutureWatcher<std::shared_ptr<vtk::VtkView>>::finished, this,
          [this, watcher, view, generation] {
            --rebuilds_pending_[view];
            try {
              if (generation == rebuild_generation_[view]) swap_view(view, watcher->result());
            } catch (const std::exception& e) {
              show_message(e.what(), 8000);
              update_status();
            }
            watcher->deleteLater();
          });
  watcher->setFuture(
      QtConcurrent::run([thread = last_rebuild_thread_, volume, substances, options] {
        *thread = std::this_thread::get_id();
        return std::make_shared<vtk::VtkView>(volume, substances, options);
      }));
}

void MainWindow::wait_for_views() {
  while (rebuilds_pending_[kRaycast] > 0 || rebuilds_pending_[kSurface] > 0) {
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
  }
}

void MainWindow::swap_view(int view, std::shared_ptr<vtk::VtkView> next) {
  std::shared_ptr<vtk::VtkView>& slot = vtk_views_[view];
  windows_[view]->RemoveRenderer(view_renderer(view));
  // The view it replaces is freed here: nothing else holds it.
  slot = std::move(next);
  // Edits made while it was being built.
  for (std::size_t i = 0; i < model_->substances().size(); ++i) {
    slot->set_substance(i, model_->substances()[i]);
  }
  vtkRenderer* r = slot->renderer();
  r->SetActiveCamera(camera_);
  r->SetBackground(0, 0, 0);
  windows_[view]->AddRenderer(r);
  for (auto& prop : props_) {
    if (prop[static_cast<std::size_t>(view)]) r->AddActor(prop[static_cast<std::size_t>(view)]);
  }
  // The plane widget draws in the renderer it was given: the new one, from now on (also
  // when the clip is off and the widget is enabled later); re-enabling moves it there.
  planes_[view]->SetCurrentRenderer(r);
  if (widgets_enabled_ && model_->clip_enabled()) {
    planes_[view]->Off();
    planes_[view]->On();
  }
  apply_clip();
  if (isVisible()) render_all();  // (the constructor swaps in views it was given, unshown)
}

void MainWindow::on_camera_modified() { schedule_render(true); }

// Coalesced: one render per burst of changes; a render_all() that comes first takes the
// pending one's place. During a drag (a camera interaction, or a plane drag step) only BSR
// renders, at every step: a VTK frame takes 100-500 ms on llvmpipe and would hold it back. The
// VTK views render when the drag pauses for kVtkIdleMs, and at its release.
void MainWindow::schedule_render(bool camera_only) {
  if (!camera_only) pending_beyond_camera_ = true;
  if (render_pending_) return;
  render_pending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (!render_pending_) return;
    if (interactions_ > 0 || vtk::TrackerBridge::now_s() < tracking_live_until_) {
      render_pending_ = false;
      pull_camera();
      // A drag in the BSR view: its interactor style rendered the window for this camera
      // already (measured on the frog at 512x512: rendering it again cost 41 ms a step).
      const bool current =
          !pending_beyond_camera_ && camera_->GetMTime() == bsr_actor_->GetDrawnCameraMTime();
      pending_beyond_camera_ = false;
      if (!current) render_bsr();
      vtk_idle_timer_->start();
    } else {
      render_all();
    }
  });
}

void MainWindow::render_bsr() {
  if (!view_visible(kBsr)) return;
  enable_widgets();
  windows_[kBsr]->Render();
  update_status();
}

void MainWindow::render_vtk_views() {
  vtk_idle_timer_->stop();
  if (caps_stale_) apply_vtk_clip(true);  // a drag paused or ended: the cut gets its caps
  for (int v : {kRaycast, kSurface}) {
    if (!view_visible(v)) continue;  // a hidden view does no work at all
    if (vtk::VtkView* view = vtk_views_[v].get()) {
      view->follow_camera();
      view->prepare_frame();
    }
    const auto t0 = Clock::now();
    windows_[v]->Render();
    if (vtk_views_[v]) {
      frame_ms_[v] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
  }
  update_status();
}

void MainWindow::pull_camera() {
  double p[3], f[3], u[3];
  camera_->GetPosition(p);
  camera_->GetFocalPoint(f);
  camera_->GetViewUp(u);
  app::CameraState c;
  c.position = {p[0], p[1], p[2]};
  c.focal_point = {f[0], f[1], f[2]};
  c.view_up = {u[0], u[1], u[2]};
  c.parallel_scale = camera_->GetParallelScale();
  syncing_camera_ = true;
  try {
    model_->set_camera(c);
  } catch (const Error& e) {
    show_message(e.what(), 8000);
  }
  syncing_camera_ = false;
}

void MainWindow::push_camera() {
  if (!model_->camera()) return;
  const app::CameraState& c = *model_->camera();
  camera_->SetPosition(c.position.x, c.position.y, c.position.z);
  camera_->SetFocalPoint(c.focal_point.x, c.focal_point.y, c.focal_point.z);
  camera_->SetViewUp(c.view_up.x, c.view_up.y, c.view_up.z);
  camera_->SetParallelScale(c.parallel_scale);
  // A camera from elsewhere (a session, a standard view) may be farther from the scene than
  // the one before: without a new clipping range every view is black.
  reset_clipping_range();
}

void MainWindow::reset_clipping_range() {
  // One camera for the three renderers: the range that holds what any of them shows.
  double all[6] = {VTK_DOUBLE_MAX,  -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,
                   -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,  -VTK_DOUBLE_MAX};
  for (vtkRenderer* r : {view_renderer(kBsr), view_renderer(kRaycast), view_renderer(kSurface)}) {
    double b[6];
    r->ComputeVisiblePropBounds(b);
    if (!vtkMath::AreBoundsInitialized(b)) continue;
    for (std::size_t lo = 0; lo < 6; lo += 2) {
      all[lo] = std::min(all[lo], b[lo]);
      all[lo + 1] = std::max(all[lo + 1], b[lo + 1]);
    }
  }
  if (vtkMath::AreBoundsInitialized(all)) bsr_renderer_->ResetCameraClippingRange(all);
}

void MainWindow::fit_camera() {
  double bounds[6];
  vtk::world_bounds(model_->volume(), bounds);
  bsr_renderer_->ResetCamera(bounds);
  reset_clipping_range();
  schedule_render();
}

void MainWindow::take_bsr_work() {
  // The window also renders for widget hovers and for the VTK views' turns; BSR then hands
  // back the frame it holds. The caption and the stage line keep the last frame that did
  // work, not a 0.0 ms render of nothing.
  if (bsr_actor_->GetFramesMade() == bsr_frames_shown_) return;
  bsr_frames_shown_ = bsr_actor_->GetFramesMade();
  stage_delta_ = bsr_actor_->GetLastWork().stages;
  frame_ms_[kBsr] = bsr_actor_->GetLastWork().ms;
}

void MainWindow::render_all() {
  render_pending_ = false;
  pending_beyond_camera_ = false;
  pull_camera();
  render_bsr();  // first, so its frame is current
  render_vtk_views();
}

void MainWindow::update_status() {
  for (int i = 0; i < kViewCount; ++i) {
    QString text = QString("%1  %2 ms").arg(kViewNames[i]).arg(frame_ms_[i], 0, 'f', 1);
    if (i != kBsr && !vtk_views_[i]) {
      text = QString("%1  (building ...)").arg(kViewNames[i]);
    } else if (i == kRaycast && vtk_views_[i]->clip_ignores_permeability()) {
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

// While the plane is dragged BSR follows every step (only its clip and compositing run); the
// VTK views have the new clip plane, without their cap, and render when the drag pauses
// (schedule_render). On release every view gets the cap and renders.
void MainWindow::render_drag_step() {
  render_bsr();
  vtk_idle_timer_->start();
}

}  // namespace bsr::gui
