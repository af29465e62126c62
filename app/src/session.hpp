#pragma once
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"
#include "scene_options.hpp"

namespace bsr::app {

// The VTK views' options as a session stores them: names as the command line spells them
// (bsr_vtk/vtk_view.hpp parses them; the scene model refuses a name it does not know).
struct SessionViewOptions {
  std::string raycast_method = "raycast-cpu";  // or raycast-gpu
  std::string blend = "labels";                // labels, composite, mip, average
  double sample_distance_voxels = 0.5;         // 0.1 .. 4, the toolbar's range
  bool linear_interpolation = false;
  bool marching_cubes = false;    // the surfaces: discrete marching cubes, not flying edges
  int smoothing_iterations = 20;  // 0 .. 200
};

// The slices' grey mapping, in the image's own units: level - window / 2 is black, level +
// window / 2 white (window > 0, both finite).
struct WindowLevel {
  double window = 1.0;
  double level = 0.5;
  bool operator==(const WindowLevel& o) const { return window == o.window && level == o.level; }
  bool valid() const { return window > 0.0 && std::isfinite(window) && std::isfinite(level); }
};

// How the window lays its views out: the comparison (BSR, the ray cast and the surfaces side
// by side) or four-up (the axial, sagittal and coronal slices through the crosshair, and BSR).
enum class Layout : int { Comparison = 0, FourUp = 1 };
// "comparison", "four-up"; parse_layout gives nullopt for any other name.
const char* to_string(Layout layout);
std::optional<Layout> parse_layout(const std::string& name);

// Everything a user would lose by closing the window: what was opened, every substance's
// Table 1 properties, the camera, the plane widget, which views show, the VTK views' options.
struct Session {
  static constexpr int kVersion = 1;
  SceneOptions scene;  // files (or the phantom and its grid)
  std::vector<Substance> substances;
  glm::dvec3 camera_position{0.0}, camera_focal_point{0.0}, camera_view_up{0.0, 0.0, 1.0};
  double camera_parallel_scale = 1.0;
  glm::dvec3 plane_origin{0.0}, plane_point1{1.0, 0.0, 0.0}, plane_point2{0.0, 0.0, 1.0};
  bool clip_enabled = true;
  // Optional in the file ("extent" in "plane"): sessions saved before it was chosen cut the
  // whole plane, as the VTK views always did.
  ClipExtent cut_extent = ClipExtent::WholePlane;
  std::array<bool, 3> views_visible{true, true, true};  // BSR, ray cast, surfaces
  // Optional in the file: sessions saved before the views' options were kept load without it
  // (and keep the window's).
  std::optional<SessionViewOptions> view_options;
  // Optional in the file: sessions saved before the slices had a window/level load without it
  // (and keep the window's).
  std::optional<WindowLevel> window_level;
  // Optional in the file (sessions saved before the slice views load without them): the
  // layout ("comparison" or "four-up" in the file) and the point the slices cross at, world mm.
  std::optional<Layout> layout;
  std::optional<glm::dvec3> crosshair;
  // Optional: how opaque the labels lie over the slices (0..1).
  std::optional<float> slice_fill;
  // Optional: rulers (their two ends) and named fiducial points, world mm.
  std::vector<std::pair<glm::dvec3, glm::dvec3>> rulers;
  std::vector<std::pair<std::string, glm::dvec3>> fiducials;
  // Per tracked prop, its calibration (prop to marker or device, a rigid transform). Optional
  // in the file: sessions saved before tracking had calibrations load without it.
  std::map<std::string, glm::dmat4> calibrations;
  std::string source;  // the file it was loaded from (for messages), empty when made here
};

// JSON, written atomically: a temporary file in the same folder, flushed, then renamed over
// the target, so a crash never leaves half a session. Throws bsr::Error naming the file.
void save_session(const Session& session, const std::string& path);

// Throws bsr::Error naming the file and the first thing wrong: not JSON (a file cut short
// says so), another version, a missing or mistyped field, a substance that does not validate,
// a non-finite or degenerate camera or plane, a calibration that is not a rigid transform.
// The file goes through the gate (bsr_io/file_gate.hpp): a regular file of at most 16 MiB,
// JSON nested at most 64 deep.
Session load_session(const std::string& path);

}  // namespace bsr::app
