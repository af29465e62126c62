#pragma once
#include <QMainWindow>
#include <QString>
#include <QStringList>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bsr/clip_polygon.hpp"
#include "bsr/frame.hpp"
#include "bsr/renderer.hpp"
#include "bsr/stats.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "bsr_vtk/tracker_bridge.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "model/ortho_slices.hpp"
#include "model/scene_model.hpp"
#include "model/tracking_controller.hpp"
#include "preset.hpp"
#include "recent_files.hpp"
#include "render/view_set.hpp"
#include "session.hpp"

class QAction;
class QComboBox;
class QGridLayout;
class QListWidget;
class QMenu;
class QUndoStack;
class QDoubleSpinBox;
class QLabel;
class QSlider;
class QSpinBox;
class QTimer;
class vtkCamera;
class vtkPlaneWidget;
class vtkRenderWindow;
class vtkRenderer;
class vtkTransform;

namespace bsr::gui {

class QtViewHost;
class SlicePanel;
class SubstanceTable;
class TrackingPanel;
class ViewPane;

// What the window shows: a volume and its substances, and the VTK ray cast to compare with.
struct SceneInput {
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  std::string title;  // "phantom" or the file
  vtk::VtkMethod raycast = vtk::VtkMethod::RaycastCpu;
  app::SceneOptions source;           // what was loaded, for sessions
  std::vector<std::string> warnings;  // the readers', shown in the status bar when it opens
  // BSR's renderer, built off the GUI thread where the caller can (surface determination);
  // built by the window when absent.
  std::shared_ptr<bsr::Renderer> bsr;
  // VTK views already built (tests); the window builds those absent on workers, after it
  // opens, and shows each when it is ready.
  std::shared_ptr<vtk::VtkView> raycast_view, surface_view;
};

// Builds BSR's renderer if `input` has none and runs its stage 1 (surface voxels, normals),
// what a first picture needs: call it on a worker thread.
void prepare(SceneInput& input);

// The three views side by side on one camera (BSR, a VTK ray cast, VTK surfaces), each with
// the same plane widget, over the substances table, with the slice on the plane beside them.
//
// The window does layout and wiring. What it shows is held by one app::SceneModel
// (model/scene_model.hpp); the views, their camera, widgets and render scheduling are one
// app::ViewSet (render/view_set.hpp, no Qt) that listens to the model; the table, the slice
// panel and the menus change the model or follow it. The public members below are what the
// menus and widgets call, public so tests and --screenshot drive the window the same way.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // The views' indices (app::ViewId's values).
  enum ViewIndex { kBsr = 0, kRaycast = 1, kSurface = 2, kViewCount = app::kViewIdCount };

  explicit MainWindow(SceneInput input, QWidget* parent = nullptr);
  ~MainWindow() override;

  // The one owner of the scene's state.
  app::SceneModel& model() { return *model_; }
  const app::SceneModel& model() const { return *model_; }

  // Everything below is what the menus and widgets call, public so tests and --screenshot can
  // drive the window the same way.
  void set_plane(const glm::dvec3& origin, const glm::dvec3& point1, const glm::dvec3& point2);
  void set_clip_enabled(bool on);
  void set_substance(std::size_t index, const Substance& substance);
  // Every substance shown, or every one hidden (one edit, one notice).
  void set_all_visible(bool visible);
  void set_view_visible(int view, bool visible);
  // The stereotactic frame and the wand (resources/models), polygons in every view; in the
  // BSR view they are depth-composited with BSR's surfaces.
  void set_prop_visible(app::ShownProp prop, bool visible);
  // The prop's pose in world mm (the tracking layer drives it; BSR does no work for it).
  void set_prop_transform(app::ShownProp prop, vtkTransform* transform);
  bool view_visible(int view) const;
  // Renders every visible view now (BSR first, so its frame is current).
  void render_all();
  // Whether both VTK views have been built (they are built on workers after the window
  // opens, and each appears when ready; BSR's picture does not wait for them).
  bool vtk_views_ready() const { return view_set_->vtk_views_ready(); }
  // The frame BSR last rendered, and its stage counters.
  const Frame& bsr_frame() const;
  const Stats& bsr_stats() const;
  const bsr::Renderer& bsr_renderer() const;
  vtkCamera* camera() const;
  vtkPlaneWidget* plane_widget(int view) const;
  // Rebuilds a VTK view with other options (ray cast mapper, sample distance, interpolation,
  // blend; surface algorithm, smoothing). The new view is built on a worker thread (surface
  // extraction can take seconds) and swapped in when ready; wait_for_views() blocks until
  // every pending rebuild has landed (tests, --screenshot).
  void set_vtk_options(int view, const vtk::VtkViewOptions& options);
  const vtk::VtkViewOptions& vtk_options(int view) const;
  void wait_for_views();
  // The visible views side by side (or the one view `only`), captioned with their frame
  // times, written atomically, once every VTK view has been built.
  void save_screenshot(const std::string& path, int only = -1);
  // Saves the session (atomically) and marks the model saved. Throws bsr::Error.
  void save_session_to(const std::string& path);
  // Closing (or opening something else over) a scene with unsaved changes asks first. The
  // answer comes from a dialog, or from `prompt` where one is set (tests).
  enum class UnsavedAnswer { Save, Discard, Cancel };
  void set_unsaved_prompt(std::function<UnsavedAnswer()> prompt) {
    unsaved_prompt_ = std::move(prompt);
  }
  // True when the scene may go: nothing unsaved, or the user saved or discarded it.
  bool confirm_discard();
  // The plane widget takes no mouse press while locked: every drag turns the camera.
  void set_plane_locked(bool locked);
  bool plane_locked() const { return view_set_->plane_locked(); }
  // Fits the camera to the volume (not to the props), as the r key does.
  void fit_camera();
  // The head seen from one side (A, P, L, R, S, I: app::SceneModel::standard_camera), and the
  // plane back to its first place (coronal through the centre).
  void show_standard_view(app::StandardView view);
  void reset_plane();
  // The always-visible readout of what is under the pointer, in the BSR view or a slice.
  QString readout() const;
  // View > Layout: the methods side by side, or four-up (the axial, sagittal and coronal
  // slices through the crosshair, and BSR). The model holds it (and sessions keep it).
  void set_layout(app::Layout layout);
  // The orthogonal slice views (shown in four-up).
  SlicePanel* slice_view(app::SliceAxis axis) const;
  // What the views' captions and the stage line say, and the views' render windows (tests).
  QString caption(int view) const;
  QString stage_line() const;
  vtkRenderWindow* render_window(int view) const;
  vtkRenderer* view_renderer(int view) const;  // the view's own, not its orientation cube's
  // The VTK view shown in a pane (none until its first build lands), for tests to check that
  // a replaced view is freed.
  std::weak_ptr<const vtk::VtkView> vtk_view(int view) const {
    return view_set_->vtk_view(static_cast<app::ViewId>(view));
  }
  // The thread the last VTK view rebuild ran on (it must not be the GUI thread).
  std::thread::id last_rebuild_thread() const { return view_set_->last_rebuild_thread(); }
  // How many tracked poses have moved a prop since the window opened.
  std::size_t poses_applied() const;
  // What is under a pixel of the BSR view (x right, y down, in frame pixels): substance name,
  // voxel ijk, position in mm (LPS) and intensity, from BSR's voxel-index buffer; empty over
  // the background.
  QString describe_pixel(int x, int y) const;
  // The slice panel's current image: the plane's cut through the intensities, with outlines.
  const Frame& slice() const;
  // Tracking. Props by name: "head" turns the volume in every view (BSR re-projects: a new
  // view), "plane" carries the plane widget's rectangle (BSR only recomposites), "wand" moves
  // the wand model (BSR does nothing). Poses are relative to the volume's centre, in mm.
  vtk::TrackerBridge& tracker();
  // Takes what the bridge holds and applies it; called once per frame by the tracking timer
  // while any source runs.
  void apply_tracking();
  // Replays a pose log at its own timing through the bridge (60 Hz). Throws bsr::Error for a
  // log that cannot be read.
  void start_replay(const std::string& log_path);
  void start_replay(tracking::PoseLog log);
  bool replay_finished() const;
  // Drives the props from a 3Dconnexion SpaceMouse over hidapi (60 Hz); the left button
  // steps through head, plane and wand. Without a device it says so and keeps looking.
  void start_spacemouse();
  // Drives the props from ArUco markers (a camera or a video file, read on its own thread),
  // as the JSON file at config_path describes. Throws bsr::Error naming what is wrong.
  void start_aruco(const std::string& config_path);
  // Records every pose any source publishes from now on; stop_recording writes them as a
  // pose log (atomically) to `path`, and so does closing the window.
  void start_recording(const std::string& path);
  void stop_recording();
  // The calibration step: the prop is held in its reference pose, so its latest pose becomes
  // the reference. Returns false (and says why in the status bar) when it has no pose.
  bool calibrate_prop(const std::string& prop);
  TrackingPanel* tracking_panel() const { return tracking_panel_; }

  // Applies a preset's rules to the substances (each re-runs only what it dirties); returns
  // how many substances a rule matched.
  std::size_t apply_preset(const app::Preset& preset);
  // The window's state as a session, and back. apply_session throws bsr::Error (naming what
  // differs) if the session's substances are not this scene's. session() is not const: it
  // takes the camera as it is now into the model first.
  app::Session session();
  void apply_session(const app::Session& session);

  // File > Open recent: one action per entry (objectName recent_0, recent_1, ...), newest
  // first, each asking to open its scene or session; empty, the menu says so and is disabled.
  void set_recent(const std::vector<app::RecentEntry>& entries);
  QMenu* recent_menu() const { return recent_menu_; }
  // A message in the status bar for timeout_ms (the controller's too: the recent list's
  // faults).
  void show_message(const QString& text, int timeout_ms = 5000);
  // File > Open label map with intensity image: the two files chosen, asks for the pair.
  void request_open_pair(const QString& labels, const QString& intensity);
  // File > Open DICOM series: the folder's series listed (one chosen where there are
  // several), then asks for it as the intensity image, with `labels` (empty: substances by
  // threshold). A folder that holds none is a warning dialog naming why.
  void request_open_dicom(const QString& folder, const QString& labels);
  // Which of several series to open (tests answer without a dialog); -1 cancels. Default:
  // a QInputDialog.
  void set_series_chooser(std::function<int(const QStringList&)> chooser) {
    series_chooser_ = std::move(chooser);
  }

 signals:
  // File > Open, drag and drop: the controller loads off the GUI thread and replaces this
  // window only once the load succeeded.
  void openRequested(const bsr::app::SceneOptions& scene);
  void sessionOpenRequested(const QString& path);
  // File > Open recent > Clear list.
  void recentClearRequested();

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  // Places and shows the panes and slices for the model's layout and visible views.
  void arrange_views();
  void show_readout(const QString& text);
  // The Measurements dock's rows from the model: the rulers, then the fiducials.
  void show_measurements();
  void build_views(std::shared_ptr<bsr::Renderer> bsr, app::ViewSet::VtkViews given);
  void build_docks();
  void build_menus();
  void build_toolbar();
  // Runs what a menu action does; an exception it throws becomes a warning dialog with its
  // one-line message (the menus' single error path).
  void run_guarded(const std::function<void()>& action);
  // Runs `change`, one edit of the substances through the model, and records it for Edit >
  // Undo (the rows it changed, before and after). A change that throws records nothing and
  // the exception goes on to the caller.
  void edit_substances(const QString& what, const std::function<void()>& change);
  // A save dialog, then `save` on the path chosen (guarded), then "saved PATH".
  void save_with_dialog(const QString& title, const QString& name, const QString& filter,
                        const std::function<void(const std::string&)>& save);
  // The window's own part of a model notice: the table's rows, the panes shown, the actions'
  // checks, the toolbar's view options (the views follow the model in app::ViewSet).
  void on_model_changed(const app::Change& change);
  // The toolbar's controls set to the model's view options (a loaded session changes them).
  void show_view_options();
  // The captions, the stage line and the readout from the view set.
  void update_status();

  void tracking_tick();
  void start_tracking_timer();
  void update_tracking_sources();

  std::unique_ptr<app::SceneModel> model_;
  int model_listener_ = -1;
  QtViewHost* host_ = nullptr;  // a child of the window: it outlives view_set_
  std::unique_ptr<app::ViewSet> view_set_;
  std::array<ViewPane*, kViewCount> panes_{};
  QWidget* views_area_ = nullptr;
  QGridLayout* views_grid_ = nullptr;
  std::array<SlicePanel*, app::kSliceAxisCount> slices_{};
  std::array<QAction*, 2> layout_actions_{};   // View > Layout: comparison, four-up
  std::array<QAction*, 3> pointer_actions_{};  // crosshair, ruler, fiducial
  QListWidget* measurements_ = nullptr;        // the Measurements dock's list
  QString readout_text_;                       // what the readout line shows
  QString last_view_readout_;                  // the view set's readout when it was last taken
  std::function<UnsavedAnswer()> unsaved_prompt_;
  std::function<int(const QStringList&)> series_chooser_;

  // The tracking side (model/tracking_controller.hpp); the window only ticks it.
  std::unique_ptr<app::TrackingController> tracking_;
  QTimer* tracking_timer_ = nullptr;
  int tracking_ticks_ = 0;
  TrackingPanel* tracking_panel_ = nullptr;
  QLabel* tracking_label_ = nullptr;
  QLabel* readout_label_ = nullptr;
  QLabel* stages_label_ = nullptr;
  SlicePanel* slice_panel_ = nullptr;
  SubstanceTable* table_ = nullptr;
  std::array<QAction*, kViewCount> view_actions_{};
  std::array<QAction*, app::kShownPropCount> prop_actions_{};
  QMenu* recent_menu_ = nullptr;
  // Edit > Undo / Redo of the substances' edits (table, Show all / Hide all, presets); a
  // loaded session clears it.
  QUndoStack* undo_ = nullptr;
  QAction* clip_action_ = nullptr;
  std::vector<QAction*> cut_actions_;  // whole plane, polygon
  QAction* lock_action_ = nullptr;
  QComboBox* mapper_box_ = nullptr;
  QComboBox* blend_box_ = nullptr;
  QDoubleSpinBox* step_box_ = nullptr;
  QComboBox* interpolation_box_ = nullptr;
  QComboBox* algorithm_box_ = nullptr;
  QSpinBox* smoothing_box_ = nullptr;
  QSlider* slice_fill_ = nullptr;
};

}  // namespace bsr::gui
