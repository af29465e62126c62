#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "preset.hpp"
#include "scene_options.hpp"
#include "session.hpp"

namespace bsr::app {

// The views the window shows, in their order on screen.
enum class ViewId : int { Bsr = 0, Raycast = 1, Surface = 2 };
inline constexpr int kViewIdCount = 3;
const char* to_string(ViewId view);

// Layout (the comparison or four-up) is the session's (session.hpp): a session file names it,
// and its reader is the one place that checks the name.

// The models drawn in every view besides the volume (the stereotactic frame, the wand).
enum class ShownProp : int { Frame = 0, Wand = 1 };
inline constexpr int kShownPropCount = 2;

// The plane widget's rectangle: origin and the ends of its two edges, world mm (LPS).
struct PlaneRect {
  glm::dvec3 origin{0.0}, point1{1.0, 0.0, 0.0}, point2{0.0, 0.0, 1.0};
  bool operator==(const PlaneRect& o) const {
    return origin == o.origin && point1 == o.point1 && point2 == o.point2;
  }
};

// The shared camera (parallel projection, as BSR's view is).
struct CameraState {
  glm::dvec3 position{0.0, -1.0, 0.0}, focal_point{0.0}, view_up{0.0, 0.0, 1.0};
  double parallel_scale = 1.0;
  bool operator==(const CameraState& o) const {
    return position == o.position && focal_point == o.focal_point && view_up == o.view_up &&
           parallel_scale == o.parallel_scale;
  }
};

// The six standard views of radiology: the head seen from the patient's anterior, posterior,
// left, right, superior or inferior side.
enum class StandardView : int { Anterior, Posterior, Left, Right, Superior, Inferior };
inline constexpr int kStandardViewCount = 6;
// "A", "P", "L", "R", "S", "I".
const char* to_string(StandardView view);

// What a change notice says changed: a set of these bits, with the substances' indices, the
// view, and whether a plane move is a drag step (more follow) or its end.
enum ChangeBit : unsigned {
  kSubstancesChanged = 1u << 0,
  kPlaneChanged = 1u << 1,
  kClipChanged = 1u << 2,
  kViewsChanged = 1u << 3,
  kCameraChanged = 1u << 4,
  kViewOptionsChanged = 1u << 5,
  kPropsChanged = 1u << 6,
  kWindowLevelChanged = 1u << 7,
  kLayoutChanged = 1u << 8,
  kCrosshairChanged = 1u << 9,
  kSliceFillChanged = 1u << 10,
  kMeasurementsChanged = 1u << 11,
  kPointerModeChanged = 1u << 12,
};

// A ruler between two points and a named point, world mm (LPS), placed on the slices or on a
// surface in the 3D view.
struct Ruler {
  glm::dvec3 a{0.0}, b{0.0};
  double length_mm() const { return glm::length(b - a); }
  bool operator==(const Ruler& o) const { return a == o.a && b == o.b; }
};
struct Fiducial {
  std::string name;
  glm::dvec3 at{0.0};
  bool operator==(const Fiducial& o) const { return name == o.name && at == o.at; }
};

// What a left click or drag in a slice or on a surface does: move the crosshair (the
// default), lay a ruler (a drag in a slice; two clicks on surfaces in 3D), or place a fiducial.
enum class PointerMode : int { Crosshair = 0, Ruler = 1, Fiducial = 2 };

// The slices' window/level presets, in the image's units (Hounsfield units for CT).
struct WindowLevelPreset {
  const char* name;
  WindowLevel value;
};
inline constexpr WindowLevelPreset kCtWindowLevelPresets[] = {
    {"Brain (CT)", {100.0, 50.0}},
    {"Soft tissue (CT)", {350.0, 40.0}},
    {"Bone (CT)", {1000.0, 400.0}},
    {"Lung (CT)", {1400.0, -500.0}},
};
struct Change {
  unsigned what = 0;
  std::vector<std::size_t> substances;  // which, with kSubstancesChanged (ascending)
  std::optional<ViewId> view;           // which, with kViewOptionsChanged alone
  bool dragging = false;                // with kPlaneChanged: a step of a drag, not its end
  bool has(ChangeBit bit) const { return (what & bit) != 0; }
};

// The one owner of what the window shows: the volume, its substances (Table 1), the plane's
// rectangle and whether it cuts, which views show, the shared camera, the VTK views' options
// and the props' visibility and poses. It has no Qt and draws nothing: the views and widgets
// listen to its change notices and show what it holds, and every edit (table, menus, presets,
// sessions, tracking) goes through it. After ITK-SNAP's GlobalUIModel.
//
// Every setter validates before it changes anything (a refused value throws bsr::Error naming
// what is wrong and leaves the model as it was), changes nothing and says nothing when the
// value is the one held, and notifies the listeners once.
class SceneModel {
 public:
  // `source` is what was opened (for sessions), `title` what the window calls it, `raycast`
  // the ray cast view's mapper.
  SceneModel(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
             SceneOptions source, std::string title,
             vtk::VtkMethod raycast = vtk::VtkMethod::RaycastCpu);

  const Volume& volume() const { return *volume_; }
  const std::shared_ptr<const Volume>& shared_volume() const { return volume_; }
  const std::string& title() const { return title_; }
  const SceneOptions& source() const { return source_; }

  const std::vector<Substance>& substances() const { return substances_; }
  void set_substance(std::size_t index, const Substance& substance);
  // The same edit to several substances, one notice (a table edit on many selected rows).
  void set_substances(const std::vector<std::size_t>& indices,
                      const std::vector<Substance>& values);
  // Applies a preset's rules (preset.hpp); returns how many substances a rule matched.
  std::size_t apply_preset(const Preset& preset);

  const PlaneRect& plane() const { return plane_; }
  // Throws for a rectangle that is not finite or spans no area. `dragging`: a step of a drag.
  void set_plane(const PlaneRect& plane, bool dragging = false);
  // The default rectangle: coronal through the volume's centre, a bounding radius each way.
  PlaneRect default_plane() const;
  bool clip_enabled() const { return clip_enabled_; }
  void set_clip_enabled(bool on);
  // How far the plane cuts: the whole plane (the default; every view cuts the same
  // half-space) or only inside its rectangle (the paper's polygon). A kClipChanged notice.
  ClipExtent cut_extent() const { return cut_extent_; }
  void set_cut_extent(ClipExtent extent);

  bool view_visible(ViewId view) const { return views_visible_[index(view)]; }
  void set_view_visible(ViewId view, bool visible);
  Layout layout() const { return layout_; }
  void set_layout(Layout layout);
  // Whether a view is on screen: visible, and in the layout (four-up shows BSR alone of the
  // three, so the VTK views do no work there).
  bool view_shown(ViewId view) const {
    return view_visible(view) && (layout_ == Layout::Comparison || view == ViewId::Bsr);
  }

  // The point the slices cross at, world mm (LPS); it opens at the volume's centre. A point
  // outside the volume's world box (ortho_slices.hpp) is moved onto it; a non-finite one
  // throws. Moving it is looking around, not an edit (modified() does not change).
  const glm::dvec3& crosshair() const { return crosshair_; }
  void set_crosshair(const glm::dvec3& point);

  // Rulers and fiducials (sessions keep them). A point that is not finite, a ruler of no
  // length, or a fiducial name empty or over 64 characters throws. add_fiducial names it
  // "F-N" (the next free number) when `name` is empty, and returns the name given.
  const std::vector<Ruler>& rulers() const { return rulers_; }
  const std::vector<Fiducial>& fiducials() const { return fiducials_; }
  void add_ruler(const Ruler& ruler);
  std::string add_fiducial(const glm::dvec3& at, const std::string& name = {});
  // Removes the ruler or fiducial at `index` (out of range throws); clear removes all.
  void remove_ruler(std::size_t index);
  void remove_fiducial(std::size_t index);
  // Names a fiducial (1 to 64 characters; out of range or a bad name throws).
  void rename_fiducial(std::size_t index, const std::string& name);
  void clear_measurements();
  // The pointer's mode (not kept in sessions, not an edit).
  PointerMode pointer_mode() const { return pointer_mode_; }
  void set_pointer_mode(PointerMode mode);

  // Empty until the window has placed its camera the first time.
  const std::optional<CameraState>& camera() const { return camera_; }
  void set_camera(const CameraState& camera);
  // The camera of a standard view: looking at the volume's centre from that side, superior up
  // on screen for the four sides and anterior up from above and below (as 3D Slicer's view
  // buttons), the zoom (parallel scale) kept, or the volume fitted when there is no camera.
  CameraState standard_camera(StandardView view) const;

  // The ray cast's and the surfaces' options (the BSR view has none here).
  const vtk::VtkViewOptions& view_options(ViewId view) const;
  void set_view_options(ViewId view, const vtk::VtkViewOptions& options);

  // The slices' window/level (session.hpp). It opens as the intensities' full range, which
  // full_range() gives back (label-only volumes: 1 and 0.5).
  const WindowLevel& window_level() const { return window_level_; }
  const WindowLevel& full_range() const { return full_range_; }
  // Throws for a window that is not > 0 or a value that is not finite.
  void set_window_level(const WindowLevel& window_level);
  // How opaque the substances' colours lie over the slices' intensities, 0 (outlines only,
  // the default) to 1. Throws outside 0..1.
  float slice_fill() const { return slice_fill_; }
  void set_slice_fill(float fill);

  bool prop_visible(ShownProp prop) const { return props_visible_[index(prop)]; }
  void set_prop_visible(ShownProp prop, bool visible);
  // World mm from the prop's model coordinates.
  const glm::dmat4& prop_pose(ShownProp prop) const { return prop_poses_[index(prop)]; }
  void set_prop_pose(ShownProp prop, const glm::dmat4& pose);

  // Everything a session keeps but the trackers' calibrations (which the tracking side owns).
  Session to_session() const;
  // Checks all of `session` against this scene first (its substances must be this scene's, by
  // count and label; its view options names VTK knows), then applies all of it: one notice.
  void apply_session(const Session& session);

  // Whether anything a session keeps changed since the scene opened or was saved. Camera
  // moves do not count: looking around is not an edit, and closing should not ask about it.
  bool modified() const { return modified_; }
  void mark_saved() { modified_ = false; }

  using Listener = std::function<void(const Change&)>;
  // Listeners are called in the order they subscribed, on the thread that made the change.
  int subscribe(Listener listener);
  void unsubscribe(int id);

 private:
  static std::size_t index(ViewId v) { return static_cast<std::size_t>(v); }
  static std::size_t index(ShownProp p) { return static_cast<std::size_t>(p); }
  void notify(const Change& change);

  std::shared_ptr<const Volume> volume_;
  std::vector<Substance> substances_;
  SceneOptions source_;
  std::string title_;
  PlaneRect plane_;
  bool clip_enabled_ = true;
  ClipExtent cut_extent_ = ClipExtent::WholePlane;
  std::array<bool, kViewIdCount> views_visible_{true, true, true};
  Layout layout_ = Layout::Comparison;
  glm::dvec3 crosshair_{0.0};
  std::vector<Ruler> rulers_;
  std::vector<Fiducial> fiducials_;
  PointerMode pointer_mode_ = PointerMode::Crosshair;
  std::optional<CameraState> camera_;
  vtk::VtkViewOptions raycast_options_, surface_options_;
  WindowLevel full_range_, window_level_;
  float slice_fill_ = 0.0f;
  std::array<bool, kShownPropCount> props_visible_{false, true};
  std::array<glm::dmat4, kShownPropCount> prop_poses_{glm::dmat4(1.0), glm::dmat4(1.0)};
  bool modified_ = false;
  std::map<int, Listener> listeners_;
  int next_listener_ = 0;
};

// Whether two substances are alike in every field (what the model compares to say nothing
// when an edit changes nothing).
bool same_substance(const Substance& a, const Substance& b);

// Whether two VTK views would be built alike (every field).
bool same_view_options(const vtk::VtkViewOptions& a, const vtk::VtkViewOptions& b);

// The session's names and numbers as VTK view options over `base` (the options it does not
// keep, e.g. adaptive sampling, stay), and back. Throws bsr::Error naming a name VTK does not
// know.
vtk::VtkViewOptions raycast_options_from(const SessionViewOptions& o, vtk::VtkViewOptions base);
vtk::VtkViewOptions surface_options_from(const SessionViewOptions& o, vtk::VtkViewOptions base);
SessionViewOptions session_view_options(const vtk::VtkViewOptions& raycast,
                                        const vtk::VtkViewOptions& surface);

}  // namespace bsr::app
