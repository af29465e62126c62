#include "model/scene_model.hpp"

#include "model/ortho_slices.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bsr/error.hpp"

namespace bsr::app {

bool same_substance(const Substance& a, const Substance& b) {
  return a.name == b.name && a.label == b.label && a.colour == b.colour &&
         a.character == b.character && a.visible == b.visible && a.permeable == b.permeable &&
         a.opacity == b.opacity && a.ambient == b.ambient && a.diffuse == b.diffuse &&
         a.specular == b.specular && a.specular_exponent == b.specular_exponent &&
         a.center == b.center && a.window == b.window;
}

bool same_view_options(const vtk::VtkViewOptions& a, const vtk::VtkViewOptions& b) {
  return a.method == b.method && a.blend == b.blend &&
         a.sample_distance_voxels == b.sample_distance_voxels &&
         a.linear_interpolation == b.linear_interpolation && a.marching_cubes == b.marching_cubes &&
         a.smoothing_iterations == b.smoothing_iterations &&
         a.identity_colours == b.identity_colours && a.adaptive_sampling == b.adaptive_sampling;
}

namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A rectangle the plane widget can hold: finite, and its two edges span an area (the same
// rule a session file is held to, session.cpp).
void check_plane(const PlaneRect& p) {
  if (!finite(p.origin) || !finite(p.point1) || !finite(p.point2)) {
    throw Error("plane: a corner is not finite");
  }
  const glm::dvec3 e1 = p.point1 - p.origin, e2 = p.point2 - p.origin;
  if (!(glm::length(glm::cross(e1, e2)) >
        1e-9 * std::max(1.0, glm::dot(e1, e1) + glm::dot(e2, e2)))) {
    throw Error("plane: origin, point1 and point2 do not span a rectangle");
  }
}

void check_camera(const CameraState& c) {
  if (!finite(c.position) || !finite(c.focal_point) || !finite(c.view_up) ||
      !(c.parallel_scale > 0.0) || !std::isfinite(c.parallel_scale)) {
    throw Error("camera: not finite, or a parallel scale that is not > 0");
  }
  const glm::dvec3 look = c.focal_point - c.position;
  if (!(glm::length(look) > 1e-9) ||
      !(glm::length(glm::cross(glm::normalize(look), c.view_up)) > 1e-6)) {
    throw Error("camera: no direction of view, or the view-up along it");
  }
}

}  // namespace

const char* to_string(ViewId view) {
  switch (view) {
    case ViewId::Bsr:
      return "BSR";
    case ViewId::Raycast:
      return "VTK ray cast";
    case ViewId::Surface:
      return "VTK surfaces";
  }
  return "?";
}

SceneModel::SceneModel(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
                       SceneOptions source, std::string title, vtk::VtkMethod raycast)
    : volume_(std::move(volume)),
      substances_(std::move(substances)),
      source_(std::move(source)),
      title_(std::move(title)) {
  if (!volume_) throw Error("scene: no volume");
  for (const Substance& s : substances_) s.validate();
  plane_ = default_plane();
  if (raycast == vtk::VtkMethod::Surface)
    throw Error("scene: the ray cast view cannot be surfaces");
  raycast_options_.method = raycast;
  // The window's ray cast coarsens its sampling while the user interacts (vtk_view.hpp).
  raycast_options_.adaptive_sampling = true;
  surface_options_.method = vtk::VtkMethod::Surface;
  // The intensities' range: what intensity_normalisation() maps onto black to white.
  const IntensityNormalisation n = volume_->intensity_normalisation();
  full_range_.window = 1.0 / static_cast<double>(n.scale);
  full_range_.level = static_cast<double>(n.min) + 0.5 * full_range_.window;
  window_level_ = full_range_;
  crosshair_ = volume_->center_world();
}

void SceneModel::set_window_level(const WindowLevel& w) {
  if (!w.valid()) throw Error("scene: a window/level needs a finite window > 0 and a finite level");
  if (w == window_level_) return;
  window_level_ = w;
  modified_ = true;
  notify({kWindowLevelChanged, {}, std::nullopt, false});
}

void SceneModel::set_slice_fill(float fill) {
  if (!(fill >= 0.0f && fill <= 1.0f)) throw Error("scene: the slices' label fill must be 0..1");
  if (fill == slice_fill_) return;
  slice_fill_ = fill;
  modified_ = true;
  notify({kSliceFillChanged, {}, std::nullopt, false});
}

const char* to_string(StandardView view) {
  static constexpr const char* kNames[kStandardViewCount] = {"A", "P", "L", "R", "S", "I"};
  return kNames[static_cast<int>(view)];
}

CameraState SceneModel::standard_camera(StandardView view) const {
  // LPS: +x is the patient's left, +y posterior, +z superior. `side` is where the camera is,
  // seen from the volume's centre.
  glm::dvec3 side{0.0}, up{0.0, 0.0, 1.0};
  switch (view) {
    case StandardView::Anterior:
      side = {0, -1, 0};
      break;
    case StandardView::Posterior:
      side = {0, 1, 0};
      break;
    case StandardView::Left:
      side = {1, 0, 0};
      break;
    case StandardView::Right:
      side = {-1, 0, 0};
      break;
    case StandardView::Superior:
      side = {0, 0, 1}, up = {0, -1, 0};
      break;
    case StandardView::Inferior:
      side = {0, 0, -1}, up = {0, -1, 0};
      break;
  }
  const glm::dvec3 c = volume_->center_world();
  const double r = volume_->bounding_radius_mm();
  CameraState out;
  out.focal_point = c;
  // Parallel projection: the distance only has to put the camera outside the volume (the
  // views reset their clipping range to the scene).
  out.position = c + 2.0 * r * side;
  out.view_up = up;
  out.parallel_scale = camera_ ? camera_->parallel_scale : r;
  return out;
}

PlaneRect SceneModel::default_plane() const {
  const glm::dvec3 c = volume_->center_world();
  const double r = volume_->bounding_radius_mm();
  return {c + glm::dvec3(-r, 0, -r), c + glm::dvec3(r, 0, -r), c + glm::dvec3(-r, 0, r)};
}

void SceneModel::set_substance(std::size_t index, const Substance& substance) {
  set_substances({index}, {substance});
}

void SceneModel::set_substances(const std::vector<std::size_t>& indices,
                                const std::vector<Substance>& values) {
  if (indices.size() != values.size()) throw Error("scene: substances and indices differ");
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::size_t i = indices[k];
    if (i >= substances_.size()) {
      throw Error("scene: no substance " + std::to_string(i) + " (the scene has " +
                  std::to_string(substances_.size()) + ")");
    }
    if (values[k].label != substances_[i].label) {
      throw Error("scene: substance " + std::to_string(i) + " has label " +
                  std::to_string(substances_[i].label) + ", not " +
                  std::to_string(values[k].label));
    }
    values[k].validate();
  }
  Change change;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (same_substance(substances_[indices[k]], values[k])) continue;
    substances_[indices[k]] = values[k];
    change.substances.push_back(indices[k]);
  }
  if (change.substances.empty()) return;
  std::sort(change.substances.begin(), change.substances.end());
  change.substances.erase(std::unique(change.substances.begin(), change.substances.end()),
                          change.substances.end());
  change.what = kSubstancesChanged;
  modified_ = true;
  notify(change);
}

std::size_t SceneModel::apply_preset(const Preset& preset) {
  std::vector<Substance> next = substances_;
  const std::size_t matched = app::apply_preset(preset, next);
  std::vector<std::size_t> indices(next.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  set_substances(indices, next);
  return matched;
}

void SceneModel::set_plane(const PlaneRect& plane, bool dragging) {
  check_plane(plane);
  // The end of a drag is a notice even where the last step already put the plane there: it
  // is what tells the VTK views to build their caps.
  if (plane == plane_ && dragging) return;
  if (!(plane == plane_)) modified_ = true;
  plane_ = plane;
  Change change;
  change.what = kPlaneChanged;
  change.dragging = dragging;
  notify(change);
}

void SceneModel::set_clip_enabled(bool on) {
  if (on == clip_enabled_) return;
  clip_enabled_ = on;
  modified_ = true;
  notify({kClipChanged, {}, std::nullopt, false});
}

void SceneModel::set_cut_extent(ClipExtent extent) {
  if (extent == cut_extent_) return;
  cut_extent_ = extent;
  modified_ = true;
  notify({kClipChanged, {}, std::nullopt, false});
}

void SceneModel::set_layout(Layout layout) {
  if (layout == layout_) return;
  layout_ = layout;
  modified_ = true;
  notify({kLayoutChanged, {}, std::nullopt, false});
}

void SceneModel::set_crosshair(const glm::dvec3& point) {
  if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) {
    throw Error("scene: the crosshair must be a finite point");
  }
  const glm::dvec3 p = clamp_to_box(world_box(*volume_), point);
  if (p == crosshair_) return;
  crosshair_ = p;
  notify({kCrosshairChanged, {}, std::nullopt, false});
}

namespace {

bool finite_point(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void check_ruler(const Ruler& r) {
  if (!finite_point(r.a) || !finite_point(r.b)) throw Error("scene: a ruler's ends must be finite");
  if (!(r.length_mm() > 0.0)) throw Error("scene: a ruler needs two different ends");
}

void check_fiducial(const Fiducial& f) {
  if (!finite_point(f.at)) throw Error("scene: a fiducial must be a finite point");
  if (f.name.empty() || f.name.size() > 64) {
    throw Error("scene: a fiducial's name must be 1 to 64 characters");
  }
}

}  // namespace

void SceneModel::add_ruler(const Ruler& ruler) {
  check_ruler(ruler);
  rulers_.push_back(ruler);
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
}

std::string SceneModel::add_fiducial(const glm::dvec3& at, const std::string& name) {
  Fiducial f{name, at};
  for (int n = 1; f.name.empty(); ++n) {
    const std::string candidate = "F-" + std::to_string(n);
    if (std::none_of(fiducials_.begin(), fiducials_.end(),
                     [&](const Fiducial& o) { return o.name == candidate; })) {
      f.name = candidate;
    }
  }
  check_fiducial(f);
  fiducials_.push_back(f);
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
  return f.name;
}

void SceneModel::remove_ruler(std::size_t index) {
  if (index >= rulers_.size()) throw Error("scene: no ruler " + std::to_string(index + 1));
  rulers_.erase(rulers_.begin() + static_cast<std::ptrdiff_t>(index));
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
}

void SceneModel::remove_fiducial(std::size_t index) {
  if (index >= fiducials_.size()) throw Error("scene: no fiducial " + std::to_string(index + 1));
  fiducials_.erase(fiducials_.begin() + static_cast<std::ptrdiff_t>(index));
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
}

void SceneModel::rename_fiducial(std::size_t index, const std::string& name) {
  if (index >= fiducials_.size()) throw Error("scene: no fiducial " + std::to_string(index + 1));
  Fiducial f = fiducials_[index];
  f.name = name;
  check_fiducial(f);
  if (f == fiducials_[index]) return;
  fiducials_[index] = f;
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
}

void SceneModel::clear_measurements() {
  if (rulers_.empty() && fiducials_.empty()) return;
  rulers_.clear();
  fiducials_.clear();
  modified_ = true;
  notify({kMeasurementsChanged, {}, std::nullopt, false});
}

void SceneModel::set_pointer_mode(PointerMode mode) {
  if (mode == pointer_mode_) return;
  pointer_mode_ = mode;
  notify({kPointerModeChanged, {}, std::nullopt, false});
}

void SceneModel::set_view_visible(ViewId view, bool visible) {
  if (views_visible_[index(view)] == visible) return;
  views_visible_[index(view)] = visible;
  modified_ = true;
  notify({kViewsChanged, {}, view, false});
}

void SceneModel::set_camera(const CameraState& camera) {
  check_camera(camera);
  if (camera_ && *camera_ == camera) return;
  camera_ = camera;
  notify({kCameraChanged, {}, std::nullopt, false});
}

const vtk::VtkViewOptions& SceneModel::view_options(ViewId view) const {
  if (view == ViewId::Raycast) return raycast_options_;
  if (view == ViewId::Surface) return surface_options_;
  throw Error(std::string("scene: the ") + to_string(view) + " view has no VTK options");
}

void SceneModel::set_view_options(ViewId view, const vtk::VtkViewOptions& options) {
  if (view == ViewId::Bsr) {
    throw Error(std::string("scene: the ") + to_string(view) + " view has no VTK options");
  }
  vtk::VtkViewOptions& held = view == ViewId::Raycast ? raycast_options_ : surface_options_;
  const bool surface_method = options.method == vtk::VtkMethod::Surface;
  if (surface_method != (view == ViewId::Surface)) {
    throw Error(std::string("scene: the ") + to_string(view) + " view cannot use method " +
                vtk::to_string(options.method));
  }
  if (!(options.sample_distance_voxels > 0.0) || !std::isfinite(options.sample_distance_voxels) ||
      options.smoothing_iterations < 0) {
    throw Error("scene: a ray step that is not > 0, or negative smoothing");
  }
  if (same_view_options(held, options)) return;
  held = options;
  modified_ = true;
  notify({kViewOptionsChanged, {}, view, false});
}

void SceneModel::set_prop_visible(ShownProp prop, bool visible) {
  if (props_visible_[index(prop)] == visible) return;
  props_visible_[index(prop)] = visible;  // not in a session, so not an unsaved change
  notify({kPropsChanged, {}, std::nullopt, false});
}

void SceneModel::set_prop_pose(ShownProp prop, const glm::dmat4& pose) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(pose[c][r])) throw Error("scene: a prop pose that is not finite");
    }
  }
  if (prop_poses_[index(prop)] == pose) return;
  prop_poses_[index(prop)] = pose;
  notify({kPropsChanged, {}, std::nullopt, false});
}

Session SceneModel::to_session() const {
  Session s;
  s.scene = source_;
  // Absolute paths, so the session opens from any working folder.
  for (auto& f : s.scene.files) f = std::filesystem::absolute(f).string();
  if (!s.scene.intensity.empty()) {
    s.scene.intensity = std::filesystem::absolute(s.scene.intensity).string();
  }
  if (!s.scene.colours.empty()) {
    s.scene.colours = std::filesystem::absolute(s.scene.colours).string();
  }
  s.substances = substances_;
  if (camera_) {
    s.camera_position = camera_->position;
    s.camera_focal_point = camera_->focal_point;
    s.camera_view_up = camera_->view_up;
    s.camera_parallel_scale = camera_->parallel_scale;
  }
  s.plane_origin = plane_.origin;
  s.plane_point1 = plane_.point1;
  s.plane_point2 = plane_.point2;
  s.clip_enabled = clip_enabled_;
  s.cut_extent = cut_extent_;
  s.views_visible = views_visible_;
  s.view_options = session_view_options(raycast_options_, surface_options_);
  s.window_level = window_level_;
  s.layout = layout_;
  s.slice_fill = slice_fill_;
  s.rulers.reserve(rulers_.size());
  for (const Ruler& r : rulers_) s.rulers.push_back({r.a, r.b});
  for (const Fiducial& f : fiducials_) s.fiducials.push_back({f.name, f.at});
  s.crosshair = crosshair_;
  return s;
}

void SceneModel::apply_session(const Session& s) {
  const std::string where = s.source.empty() ? std::string("session") : s.source;
  if (s.substances.size() != substances_.size()) {
    throw Error(where + ": has " + std::to_string(s.substances.size()) +
                " substances, the scene loaded has " + std::to_string(substances_.size()));
  }
  for (std::size_t i = 0; i < substances_.size(); ++i) {
    if (s.substances[i].label != substances_[i].label) {
      throw Error(where + ": substance " + std::to_string(i) + " has label " +
                  std::to_string(s.substances[i].label) + ", the scene's has " +
                  std::to_string(substances_[i].label));
    }
    s.substances[i].validate();
  }
  const PlaneRect plane{s.plane_origin, s.plane_point1, s.plane_point2};
  const CameraState camera{s.camera_position, s.camera_focal_point, s.camera_view_up,
                           s.camera_parallel_scale};
  vtk::VtkViewOptions raycast = raycast_options_, surface = surface_options_;
  try {
    check_plane(plane);
    check_camera(camera);
    if (s.view_options) {
      raycast = raycast_options_from(*s.view_options, raycast);
      surface = surface_options_from(*s.view_options, surface);
    }
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  const WindowLevel window_level = s.window_level.value_or(window_level_);
  if (!window_level.valid()) {
    throw Error(where + ": a window/level needs a finite window > 0 and a finite level");
  }
  const Layout layout = s.layout.value_or(layout_);
  std::vector<Ruler> rulers;
  std::vector<Fiducial> fiducials;
  try {
    for (const auto& [a, b] : s.rulers) {
      rulers.push_back({a, b});
      check_ruler(rulers.back());
    }
    for (const auto& [name, at] : s.fiducials) {
      fiducials.push_back({name, at});
      check_fiducial(fiducials.back());
    }
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  const float slice_fill = s.slice_fill.value_or(slice_fill_);
  if (!(slice_fill >= 0.0f && slice_fill <= 1.0f)) {
    throw Error(where + ": the slices' label fill must be 0..1");
  }
  glm::dvec3 crosshair = crosshair_;
  if (s.crosshair) {
    const glm::dvec3& c = *s.crosshair;
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
      throw Error(where + ": the crosshair must be a finite point");
    }
    crosshair = clamp_to_box(world_box(*volume_), c);
  }
  // Everything checked: nothing below throws, so a refused session changes nothing.
  Change change;
  for (std::size_t i = 0; i < substances_.size(); ++i) {
    if (same_substance(substances_[i], s.substances[i])) continue;
    substances_[i] = s.substances[i];
    change.substances.push_back(i);
  }
  if (!change.substances.empty()) change.what |= kSubstancesChanged;
  if (!(plane == plane_)) change.what |= kPlaneChanged;
  if (s.clip_enabled != clip_enabled_ || s.cut_extent != cut_extent_) {
    change.what |= kClipChanged;
  }
  if (s.views_visible != views_visible_) change.what |= kViewsChanged;
  if (!camera_ || !(*camera_ == camera)) change.what |= kCameraChanged;
  if (!same_view_options(raycast, raycast_options_) ||
      !same_view_options(surface, surface_options_)) {
    change.what |= kViewOptionsChanged;
  }
  if (!(window_level == window_level_)) change.what |= kWindowLevelChanged;
  if (layout != layout_) change.what |= kLayoutChanged;
  if (crosshair != crosshair_) change.what |= kCrosshairChanged;
  if (slice_fill != slice_fill_) change.what |= kSliceFillChanged;
  if (rulers != rulers_ || fiducials != fiducials_) change.what |= kMeasurementsChanged;
  rulers_ = std::move(rulers);
  fiducials_ = std::move(fiducials);
  slice_fill_ = slice_fill;
  layout_ = layout;
  crosshair_ = crosshair;
  plane_ = plane;
  window_level_ = window_level;
  clip_enabled_ = s.clip_enabled;
  cut_extent_ = s.cut_extent;
  views_visible_ = s.views_visible;
  camera_ = camera;
  raycast_options_ = raycast;
  surface_options_ = surface;
  // What was just opened is what is saved.
  modified_ = false;
  if (change.what != 0) notify(change);
}

int SceneModel::subscribe(Listener listener) {
  const int id = next_listener_++;
  listeners_.emplace(id, std::move(listener));
  return id;
}

void SceneModel::unsubscribe(int id) { listeners_.erase(id); }

void SceneModel::notify(const Change& change) {
  // A copy: a listener may subscribe or unsubscribe while it is called.
  const auto listeners = listeners_;
  for (const auto& [id, listener] : listeners) listener(change);
}

vtk::VtkViewOptions raycast_options_from(const SessionViewOptions& o, vtk::VtkViewOptions base) {
  const vtk::VtkMethod method = vtk::parse_vtk_method(o.raycast_method);
  if (method == vtk::VtkMethod::Surface) {
    throw Error("view_options.raycast_method '" + o.raycast_method + "' is not a ray cast");
  }
  base.method = method;
  base.blend = vtk::parse_blend(o.blend);
  base.sample_distance_voxels = o.sample_distance_voxels;
  base.linear_interpolation = o.linear_interpolation;
  return base;
}

vtk::VtkViewOptions surface_options_from(const SessionViewOptions& o, vtk::VtkViewOptions base) {
  base.method = vtk::VtkMethod::Surface;
  base.marching_cubes = o.marching_cubes;
  base.smoothing_iterations = o.smoothing_iterations;
  return base;
}

SessionViewOptions session_view_options(const vtk::VtkViewOptions& raycast,
                                        const vtk::VtkViewOptions& surface) {
  SessionViewOptions o;
  o.raycast_method = vtk::to_string(raycast.method);
  o.blend = vtk::to_string(raycast.blend);
  o.sample_distance_voxels = raycast.sample_distance_voxels;
  o.linear_interpolation = raycast.linear_interpolation;
  o.marching_cubes = surface.marching_cubes;
  o.smoothing_iterations = surface.smoothing_iterations;
  return o;
}

}  // namespace bsr::app
