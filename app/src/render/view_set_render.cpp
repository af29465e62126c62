// ViewSet: how the views render. BSR at every step of a drag, the VTK views at a pause or the
// release (schedule_render); the shared camera between VTK and the scene model; the VTK views
// built on workers and swapped in when ready; captions, the stage line and screenshots.
#include <vtkCamera.h>
#include <vtkMath.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/side_by_side.hpp"
#include "bsr_vtk/tracker_bridge.hpp"
#include "render/view_set.hpp"
#include "vtkBSRImageActor.h"
#include "vtkBSRPlaneWidget.h"

namespace bsr::app {

namespace {
using Clock = std::chrono::steady_clock;

void require_vtk_view(ViewId view) {
  if (view != ViewId::Raycast && view != ViewId::Surface) {
    throw Error(std::string("viewer: ") + to_string(view) + " is not a VTK view");
  }
}
}  // namespace

const vtk::VtkViewOptions& ViewSet::vtk_options(ViewId view) const {
  require_vtk_view(view);
  // The view shown; until the first one lands, what it is being built with.
  const std::size_t i = index(view);
  return vtk_views_[i] ? vtk_views_[i]->options() : model_.view_options(view);
}

void ViewSet::rebuild_view(ViewId view, const vtk::VtkViewOptions& options) {
  const std::size_t i = index(view);
  ++rebuilds_pending_[i];
  // Only the newest request lands: an older build finishing later is dropped.
  const int generation = ++rebuild_generation_[i];
  host_.status_changed();  // the caption says it is being built
  host_.run_on_worker([thread = last_rebuild_thread_, alive = std::weak_ptr<bool>(alive_),
                       volume = model_.shared_volume(), substances = model_.substances(), options,
                       view, generation, this]() -> std::function<void()> {
    *thread = std::this_thread::get_id();
    std::shared_ptr<vtk::VtkView> built;
    std::string failure;
    try {
      built = std::make_shared<vtk::VtkView>(volume, substances, options);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    // Back on the view set's thread, if it is still there.
    return [alive, built = std::move(built), failure, view, generation, this]() mutable {
      if (alive.expired()) return;
      const std::size_t slot = index(view);
      --rebuilds_pending_[slot];
      try {
        if (!failure.empty()) throw Error(failure);
        if (generation == rebuild_generation_[slot]) swap_view(view, std::move(built));
      } catch (const std::exception& e) {
        host_.message(e.what(), 8000);
      }
      host_.status_changed();
    };
  });
}

void ViewSet::swap_view(ViewId view, std::shared_ptr<vtk::VtkView> next) {
  const std::size_t i = index(view);
  windows_[i]->RemoveRenderer(view_renderer(view));
  if (vtk_views_[i]) windows_[i]->RemoveRenderer(vtk_views_[i]->cap_layer());
  // The view it replaces is freed here: nothing else holds it.
  vtk_views_[i] = std::move(next);
  vtk::VtkView& shown = *vtk_views_[i];
  // Edits made while it was being built.
  for (std::size_t s = 0; s < model_.substances().size(); ++s) {
    shown.set_substance(s, model_.substances()[s]);
  }
  vtkRenderer* r = shown.renderer();
  r->SetActiveCamera(camera_);
  r->SetBackground(0, 0, 0);
  windows_[i]->AddRenderer(r);
  // The cut's cap draws in a layer over the view (vtk_view.hpp), under the widget's.
  windows_[i]->AddRenderer(shown.cap_layer());
  for (auto& prop : props_) {
    if (prop[i]) r->AddActor(prop[i]);
  }
  for (auto& m : measurement_actors_) r->AddActor(m[i]);
  apply_clip();
  if (host_.shown()) render_all();  // (the constructor swaps in views it was given, unshown)
}

// Coalesced: one render per burst of changes; a render_all() that comes first takes the
// pending one's place. During a drag only BSR renders, at every step: a VTK frame takes
// 100-500 ms on llvmpipe and would hold it back.
void ViewSet::schedule_render(bool camera_only) {
  if (!camera_only) pending_beyond_camera_ = true;
  if (render_pending_) return;
  render_pending_ = true;
  host_.post([this, alive = std::weak_ptr<bool>(alive_)] {
    if (alive.expired() || !render_pending_) return;
    if (interactions_ > 0 || vtk::TrackerBridge::now_s() < tracking_live_until_) {
      render_pending_ = false;
      pull_camera();
      // A drag in the BSR view: its interactor style rendered the window for this camera
      // already (measured on the frog at 512x512: rendering it again cost 41 ms a step).
      const bool current =
          !pending_beyond_camera_ && camera_->GetMTime() == bsr_actor_->GetDrawnCameraMTime();
      pending_beyond_camera_ = false;
      if (!current) render_bsr();
      host_.start_idle_timer(kVtkIdleMs, [this] { render_vtk_views(); });
    } else {
      render_all();
    }
  });
}

void ViewSet::note_tracked_poses(double now) { tracking_live_until_ = now + 0.25; }

void ViewSet::render_bsr() {
  if (!visible(index(ViewId::Bsr))) return;
  enable_widgets();
  windows_[index(ViewId::Bsr)]->Render();
  host_.status_changed();
}

void ViewSet::render_vtk_views() {
  host_.stop_idle_timer();
  if (caps_stale_) apply_vtk_clip(true);  // a drag paused or ended: the cut gets its caps
  for (std::size_t v : {index(ViewId::Raycast), index(ViewId::Surface)}) {
    if (!visible(v)) continue;  // a hidden view does no work at all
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
  host_.status_changed();
}

void ViewSet::render_all() {
  render_pending_ = false;
  pending_beyond_camera_ = false;
  pull_camera();
  render_bsr();  // first, so its frame is current
  render_vtk_views();
}

// While the plane is dragged BSR follows every step (only its clip and compositing run); the
// VTK views have the new clip plane, without their cap, and render when the drag pauses. On
// release every view gets the cap and renders.
void ViewSet::render_drag_step() {
  render_bsr();
  host_.start_idle_timer(kVtkIdleMs, [this] { render_vtk_views(); });
}

void ViewSet::pull_camera() {
  double p[3], f[3], u[3];
  camera_->GetPosition(p);
  camera_->GetFocalPoint(f);
  camera_->GetViewUp(u);
  CameraState c;
  c.position = {p[0], p[1], p[2]};
  c.focal_point = {f[0], f[1], f[2]};
  c.view_up = {u[0], u[1], u[2]};
  c.parallel_scale = camera_->GetParallelScale();
  syncing_camera_ = true;
  try {
    model_.set_camera(c);
  } catch (const Error& e) {
    host_.message(e.what(), 8000);
  }
  syncing_camera_ = false;
}

void ViewSet::push_camera() {
  if (!model_.camera()) return;
  const CameraState& c = *model_.camera();
  camera_->SetPosition(c.position.x, c.position.y, c.position.z);
  camera_->SetFocalPoint(c.focal_point.x, c.focal_point.y, c.focal_point.z);
  camera_->SetViewUp(c.view_up.x, c.view_up.y, c.view_up.z);
  camera_->SetParallelScale(c.parallel_scale);
  // A camera from elsewhere (a session, a standard view) may be farther from the scene than
  // the one before: without a new clipping range every view is black.
  reset_clipping_range();
}

void ViewSet::reset_clipping_range() {
  // One camera for the three renderers: the range that holds what any of them shows.
  double all[6] = {VTK_DOUBLE_MAX,  -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,
                   -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,  -VTK_DOUBLE_MAX};
  for (ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) {
    double b[6];
    view_renderer(v)->ComputeVisiblePropBounds(b);
    if (!vtkMath::AreBoundsInitialized(b)) continue;
    for (std::size_t lo = 0; lo < 6; lo += 2) {
      all[lo] = std::min(all[lo], b[lo]);
      all[lo + 1] = std::max(all[lo + 1], b[lo + 1]);
    }
  }
  if (vtkMath::AreBoundsInitialized(all)) bsr_renderer_->ResetCameraClippingRange(all);
}

void ViewSet::fit_camera() {
  double bounds[6];
  vtk::world_bounds(model_.volume(), bounds);
  bsr_renderer_->ResetCamera(bounds);
  reset_clipping_range();
  schedule_render();
}

void ViewSet::take_bsr_work() {
  // The window also renders for widget hovers and for the VTK views' turns; BSR then hands
  // back the frame it holds. The caption and the stage line keep the last frame that did
  // work, not a 0.0 ms render of nothing.
  if (bsr_actor_->GetFramesMade() == bsr_frames_shown_) return;
  bsr_frames_shown_ = bsr_actor_->GetFramesMade();
  stage_delta_ = bsr_actor_->GetLastWork().stages;
  frame_ms_[index(ViewId::Bsr)] = bsr_actor_->GetLastWork().ms;
}

std::string ViewSet::caption(ViewId view) const {
  const std::size_t i = index(view);
  char text[96];
  if (view != ViewId::Bsr && !vtk_views_[i]) {
    std::snprintf(text, sizeof text, "%s  (building ...)", kViewNames[i]);
    return text;
  }
  std::snprintf(text, sizeof text, "%s  %.1f ms", kViewNames[i], frame_ms_[i]);
  std::string out = text;
  if (rebuilds_pending_[i] > 0) out += "  (rebuilding ...)";
  if (view != ViewId::Bsr) out += vtk_views_[i]->notes();  // BSR shows as asked
  return out;
}

std::string ViewSet::stage_line() const {
  std::string out = "BSR stages (last frame):";
  for (std::size_t s = 0; s < kStageCount; ++s) {
    char stage[96];
    std::snprintf(stage, sizeof stage, "  %s %llux %.2f ms", to_string(static_cast<Stage>(s)),
                  static_cast<unsigned long long>(stage_delta_.stages[s].runs),
                  stage_delta_.stages[s].total_ms);
    out += stage;
  }
  return out;
}

Frame ViewSet::screenshot(std::optional<ViewId> only) const {
  std::vector<Frame> frames;
  std::vector<std::string> captions;
  for (std::size_t i = 0; i < kViewCount; ++i) {
    if (!visible(i) || (only && index(*only) != i)) continue;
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
    f.rgba.resize(static_cast<std::size_t>(f.width) * static_cast<std::size_t>(h) * 4);
    f.height = h;
    ptrs.push_back(&f);
  }
  return vtk::side_by_side(ptrs, captions);
}

}  // namespace bsr::app
