#pragma once
// The three views and how they render, with no Qt: the shared camera, BSR's and the VTK
// views' renderers, the plane widgets, the props and orientation markers, and the render
// scheduling. It listens to the scene model (model/scene_model.hpp) and shows what its
// notices say changed. The toolkit it runs in (Qt in the window, a plain queue in tests) is
// reached only through ViewHost.
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "bsr/clip_polygon.hpp"
#include "bsr/frame.hpp"
#include "bsr/renderer.hpp"
#include "bsr/stats.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "model/scene_model.hpp"

class vtkActor;
class vtkBSRImageActor;
class vtkBSRInteractorStyle;
class vtkBSRPlaneWidget;
class vtkCamera;
class vtkOrientationMarkerWidget;
class vtkPlaneWidget;
class vtkPolyData;
class vtkRenderer;

namespace bsr::app {

// What the view set needs from the event loop it runs in.
class ViewHost {
 public:
  virtual ~ViewHost() = default;
  // Runs `task` on this thread once the event being handled is done.
  virtual void post(std::function<void()> task) = 0;
  // (Re)starts the one idle timer: `fire` runs `ms` from now unless the timer is restarted or
  // stopped first.
  virtual void start_idle_timer(int ms, std::function<void()> fire) = 0;
  virtual void stop_idle_timer() = 0;
  // Runs `work` on a worker thread, then what it returns on this thread.
  virtual void run_on_worker(std::function<std::function<void()>()> work) = 0;
  // A message for the user: a refusal, a warning, a prop that could not be read.
  virtual void message(const std::string& text, int timeout_ms) = 0;
  // The captions, the stage line or the pointer readout changed.
  virtual void status_changed() = 0;
  // Whether the views are on screen (a render before then draws what nobody sees).
  virtual bool shown() const = 0;
};

class ViewSet {
 public:
  static constexpr int kViewCount = kViewIdCount;
  static constexpr const char* kViewNames[kViewCount] = {"BSR", "VTK ray cast", "VTK surfaces"};
  using Windows = std::array<vtkSmartPointer<vtkRenderWindow>, kViewCount>;
  using VtkViews = std::array<std::shared_ptr<vtk::VtkView>, kViewCount>;

  // `windows`: one per view, each with its interactor (a Qt widget's, or an offscreen one).
  // `bsr`: BSR's renderer for the model's volume and substances. `given`: VTK views built
  // already (tests); those absent are built on workers, and each appears when it is ready
  // (its pane shows an empty renderer on the same camera until then). `resource_dir` holds
  // the props' models (models/*.vtp). The host and the model outlive the view set.
  ViewSet(SceneModel& model, std::shared_ptr<bsr::Renderer> bsr, Windows windows, ViewHost& host,
          VtkViews given, const std::string& resource_dir);
  ~ViewSet();
  ViewSet(const ViewSet&) = delete;
  ViewSet& operator=(const ViewSet&) = delete;

  // Renders every visible view now (BSR first, so its frame is current).
  void render_all();
  // Coalesced: one render per burst of changes, after the event being handled. During a drag
  // (a camera interaction, a plane drag step, tracked poses) only BSR renders; the VTK views
  // render once it pauses for kVtkIdleMs, and at its release. camera_only: the request is a
  // camera change alone (the BSR window may have drawn it already).
  void schedule_render(bool camera_only = false);
  // Tracked poses moved something at `now` (TrackerBridge::now_s()): for a quarter second the
  // VTK views wait, as they do during a drag.
  void note_tracked_poses(double now);
  // Fits the camera to the volume (not to the props), as the r key does.
  void fit_camera();
  // The plane widgets take no mouse press while locked: every drag turns the camera.
  void set_plane_locked(bool locked);
  bool plane_locked() const { return plane_locked_; }
  // The shared vtkCamera into the model now (it is taken at each render otherwise).
  void pull_camera();
  // VTK widgets need initialised interactors (a Qt widget's once shown); the first render
  // after that enables them.
  void enable_widgets();

  // Whether a VTK view is being built or rebuilt, and whether both have been built.
  bool rebuilds_pending() const { return rebuilds_pending_[1] > 0 || rebuilds_pending_[2] > 0; }
  bool vtk_views_ready() const { return vtk_views_[1] && vtk_views_[2]; }
  // The VTK view's options: the view shown's, or what it is being built with.
  const vtk::VtkViewOptions& vtk_options(ViewId view) const;
  // The thread the last VTK view build ran on (it must not be this one).
  std::thread::id last_rebuild_thread() const { return last_rebuild_thread_->load(); }
  // The VTK view shown (none until its first build lands), for tests to check that a replaced
  // view is freed.
  std::weak_ptr<const vtk::VtkView> vtk_view(ViewId view) const { return vtk_views_[index(view)]; }

  // The visible views side by side (or the view `only`), captioned with their frame times.
  // Throws bsr::Error when no view is visible.
  Frame screenshot(std::optional<ViewId> only) const;
  // What a view's caption and the stage line say: the last frame that did work.
  std::string caption(ViewId view) const;
  std::string stage_line() const;
  // What is under a pixel of the BSR view (x right, y down, in frame pixels): substance name,
  // voxel ijk, position in mm (LPS) and intensity, from BSR's voxel-index buffer; empty over
  // the background.
  std::string describe_pixel(int x, int y) const;
  // The surface voxel under a pixel of the BSR view (x right, y down), from its voxel-index
  // buffer: substance index, voxel index, voxel centre in world mm, and the surface point
  // itself from BSR's depth (the pixel's ray at its depth); nullopt over the background. A
  // click there (no drag) moves the model's crosshair to the voxel, or puts a ruler's end or
  // a fiducial on the surface point.
  struct Pick {
    std::size_t substance = 0;
    std::int64_t voxel = 0;
    glm::dvec3 world{0.0};
    glm::dvec3 surface{0.0};
  };
  std::optional<Pick> pick(int x, int y) const;
  // The first end of a ruler laid in the BSR view (Ruler mode), until its second click.
  const std::optional<glm::dvec3>& ruler_pending() const { return ruler_pending_; }
  // The pointer readout: what is under the pointer in the BSR view.
  const std::string& readout() const { return readout_; }

  const Frame& bsr_frame() const;
  const bsr::Renderer& bsr_renderer() const { return *bsr_; }
  vtkCamera* camera() const;
  vtkPlaneWidget* plane_widget(ViewId view) const;
  vtkRenderWindow* render_window(ViewId view) const;
  vtkRenderer* view_renderer(ViewId view) const;  // the view's own, not its orientation cube's

 private:
  static std::size_t index(ViewId v) { return static_cast<std::size_t>(v); }
  void build_views();
  void build_props();
  void show_props();
  // The rulers (lines) and fiducials (spheres) in every view, from the model.
  void build_measurements();
  void show_measurements();
  void on_model_changed(const Change& change);
  void on_plane_moved(std::size_t source, bool released);
  void on_mouse_move();
  void on_left_press();
  void on_left_release();
  std::optional<Pick> pick_at_event() const;
  void show_plane(bool dragging);
  // Each plane widget on in its window's widget layer while the clip is on, off otherwise.
  void show_plane_widgets();
  void apply_clip(bool with_caps = true);
  void apply_vtk_clip(bool with_caps);
  std::optional<ClipPolygon> model_clip() const;
  void rebuild_view(ViewId view, const vtk::VtkViewOptions& options);
  void swap_view(ViewId view, std::shared_ptr<vtk::VtkView> next);
  void render_drag_step();
  void render_bsr();
  void render_vtk_views();
  // The model's camera onto the vtkCamera, with a clipping range that fits the scene.
  void push_camera();
  void reset_clipping_range();
  // After the BSR window rendered: the caption's and stage line's figures from the actor's
  // last render that made a new frame.
  void take_bsr_work();
  // On screen: visible, and in the model's layout (a view off screen does no work at all).
  bool visible(std::size_t view) const { return model_.view_shown(static_cast<ViewId>(view)); }

  SceneModel& model_;
  ViewHost& host_;
  int model_listener_ = -1;
  std::shared_ptr<bsr::Renderer> bsr_;
  Windows windows_;
  std::string resource_dir_;
  // How long a drag must pause before the VTK views render: longer than the gap between
  // two mouse moves (10-20 ms), short enough to feel like a response.
  static constexpr int kVtkIdleMs = 250;
  // A window's layers: 0 the view, 1 the cut's cap (the VTK views), 2 the plane widget.
  static constexpr int kWidgetLayer = 2;

  vtkSmartPointer<vtkCamera> camera_;
  vtkSmartPointer<vtkRenderer> bsr_renderer_;
  vtkSmartPointer<vtkBSRImageActor> bsr_actor_;
  // The ray cast's and the surfaces' views (indexed by ViewId; none at Bsr), empty until
  // their first build lands; their windows show the placeholder renderers until then.
  VtkViews vtk_views_;
  std::array<vtkSmartPointer<vtkRenderer>, kViewCount> placeholders_;
  // Each window's top layer (kWidgetLayer), which the plane widget draws in: over the view and
  // the cut's cap, with a depth buffer of its own (view_set.cpp, the constructor).
  std::array<vtkSmartPointer<vtkRenderer>, kViewCount> widget_layers_;
  std::array<vtkSmartPointer<vtkBSRPlaneWidget>, kViewCount> planes_;
  std::array<vtkSmartPointer<vtkBSRInteractorStyle>, kViewCount> styles_;
  std::array<vtkSmartPointer<vtkOrientationMarkerWidget>, kViewCount> markers_;
  std::array<std::array<vtkSmartPointer<vtkActor>, kViewCount>, kShownPropCount> props_;
  // The rulers' and the fiducials' actors, one per view each (their polydata shared).
  std::array<std::array<vtkSmartPointer<vtkActor>, kViewCount>, 2> measurement_actors_;
  vtkSmartPointer<vtkPolyData> ruler_lines_, fiducial_spheres_;
  std::optional<glm::dvec3> ruler_pending_;  // a 3D ruler's first end, until its second click

  bool render_pending_ = false;
  bool pending_beyond_camera_ = false;
  int interactions_ = 0;     // camera drags under way (the styles' Start/EndInteractionEvent)
  bool caps_stale_ = false;  // the VTK views' clip was set by a drag step, without caps
  double tracking_live_until_ = 0.0;  // on TrackerBridge::now_s()'s clock
  bool syncing_plane_ = false;
  bool syncing_camera_ = false;
  bool widgets_enabled_ = false;
  bool plane_locked_ = false;

  // The last frame of each view that did work, and BSR's stages in it: a render that only
  // redrew the frame held (a widget's hover, a VTK view's turn) does not replace them.
  std::array<double, kViewCount> frame_ms_{};
  Stats stage_delta_{};
  std::uint64_t bsr_frames_shown_ = 0;  // the actor's frames already taken into the figures
  std::string readout_ = "pointer: move over the BSR view";
  std::array<int, 2> press_at_{-1000, -1000};  // the BSR view's last left press

  std::array<int, kViewCount> rebuilds_pending_{};
  std::array<int, kViewCount> rebuild_generation_{};
  // Shared with the workers: a build may outlive the view set it was for.
  std::shared_ptr<std::atomic<std::thread::id>> last_rebuild_thread_ =
      std::make_shared<std::atomic<std::thread::id>>();
  // Cleared when the view set goes: a build landing after that is dropped.
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

}  // namespace bsr::app
