#include "session.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_tracking/pose.hpp"
#include "cli_values.hpp"
#include "json_reader.hpp"

namespace bsr::app {

namespace {

using nlohmann::json;

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

}  // namespace

const char* to_string(Layout layout) { return layout == Layout::FourUp ? "four-up" : "comparison"; }

std::optional<Layout> parse_layout(const std::string& name) {
  if (name == "comparison") return Layout::Comparison;
  if (name == "four-up") return Layout::FourUp;
  return std::nullopt;
}

void save_session(const Session& s, const std::string& path) {
  json j;
  j["bsr_viewer_session"] = Session::kVersion;
  json scene;
  scene["phantom"] = s.scene.phantom;
  scene["labels"] = detail::file_name_json(s.scene.files.empty() ? "" : s.scene.files[0]);
  scene["intensity"] = detail::file_name_json(s.scene.intensity);
  if (!s.scene.dicom_series.empty()) scene["dicom_series"] = s.scene.dicom_series;
  scene["colours"] = detail::file_name_json(s.scene.colours);
  scene["thresholds"] = s.scene.thresholds;
  scene["phantom_dims"] = s.scene.phantom_dims;
  scene["spacing"] = s.scene.spacing;
  scene["noise"] = s.scene.noise;
  j["scene"] = scene;
  json subs = json::array();
  for (const Substance& x : s.substances) {
    subs.push_back({{"name", x.name},
                    {"label", x.label},
                    {"colour", {x.colour.r, x.colour.g, x.colour.b}},
                    {"character", to_string(x.character)},
                    {"visible", x.visible},
                    {"permeable", x.permeable},
                    {"opacity", x.opacity},
                    {"ambient", x.ambient},
                    {"diffuse", x.diffuse},
                    {"specular", x.specular},
                    {"specular_exponent", x.specular_exponent},
                    {"center", x.center},
                    {"window", x.window}});
  }
  j["substances"] = subs;
  j["camera"] = {{"position", vec(s.camera_position)},
                 {"focal_point", vec(s.camera_focal_point)},
                 {"view_up", vec(s.camera_view_up)},
                 {"parallel_scale", s.camera_parallel_scale}};
  j["plane"] = {{"origin", vec(s.plane_origin)},
                {"point1", vec(s.plane_point1)},
                {"point2", vec(s.plane_point2)},
                {"enabled", s.clip_enabled},
                {"extent", to_string(s.cut_extent)}};
  j["views"] = {{"bsr", s.views_visible[0]},
                {"raycast", s.views_visible[1]},
                {"surface", s.views_visible[2]}};
  if (s.view_options) {
    const SessionViewOptions& o = *s.view_options;
    j["view_options"] = {{"raycast_method", o.raycast_method},
                         {"blend", o.blend},
                         {"sample_distance_voxels", o.sample_distance_voxels},
                         {"linear_interpolation", o.linear_interpolation},
                         {"marching_cubes", o.marching_cubes},
                         {"smoothing_iterations", o.smoothing_iterations}};
  }
  if (s.window_level) {
    j["window_level"] = {{"window", s.window_level->window}, {"level", s.window_level->level}};
  }
  if (s.layout) j["layout"] = to_string(*s.layout);
  if (s.crosshair) j["crosshair"] = vec(*s.crosshair);
  if (s.slice_fill) j["slice_fill"] = *s.slice_fill;
  if (!s.rulers.empty() || !s.fiducials.empty()) {
    json rulers = json::array();
    for (const auto& [a, b] : s.rulers) rulers.push_back({{"a", vec(a)}, {"b", vec(b)}});
    json fiducials = json::array();
    for (const auto& [name, at] : s.fiducials)
      fiducials.push_back({{"name", name}, {"at", vec(at)}});
    j["measurements"] = {{"rulers", rulers}, {"fiducials", fiducials}};
  }
  json calibration = json::object();
  for (const auto& [prop, m] : s.calibrations) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    calibration[prop] = rows;
  }
  j["tracking"] = {{"calibration", calibration}};

  write_file_atomically(path, j.dump(2) + "\n");
}

namespace {

Session read_session(const std::string& path) {
  const json j = io::parse_json(io::read_text_file(path, "session"), path, "session");
  const detail::JsonReader r{path};
  if (!j.is_object() || !j.contains("bsr_viewer_session")) {
    throw Error(path + ": not a bsr-viewer session (no 'bsr_viewer_session' version)");
  }
  detail::check_version(path, j["bsr_viewer_session"], Session::kVersion, "session");
  Session s;
  s.source = path;
  const json& scene = r.at(j, "scene", "session");
  s.scene.phantom = r.boolean(scene, "phantom", "scene");
  const std::string labels = r.file_name(scene, "labels", "scene");
  if (!labels.empty()) s.scene.files = {labels};
  s.scene.intensity = r.file_name(scene, "intensity", "scene");
  if (scene.contains("dicom_series")) {
    s.scene.dicom_series = r.string(scene, "dicom_series", "scene");
  }
  s.scene.colours = r.file_name(scene, "colours", "scene");
  const json& th = r.at(scene, "thresholds", "scene");
  if (!th.is_array()) throw Error(path + ": scene.thresholds is not a list");
  for (const auto& t : th) {
    if (!t.is_number()) throw Error(path + ": scene.thresholds holds a non-number");
    s.scene.thresholds.push_back(t.get<double>());
  }
  s.scene.phantom_dims = r.string(scene, "phantom_dims", "scene");
  s.scene.spacing = r.string(scene, "spacing", "scene");
  s.scene.noise = r.number(scene, "noise", "scene");

  const json& subs = r.at(j, "substances", "session");
  if (!subs.is_array()) throw Error(path + ": substances is not a list");
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const json& x = subs[i];
    const std::string where = "substances[" + std::to_string(i) + "]";
    Substance sub;
    sub.name = r.string(x, "name", where);
    const double label = r.number(x, "label", where);
    if (label < 0 || label > 65535 || label != std::floor(label)) {
      throw Error(detail::message(path, where, ".label is not a label value 0..65535"));
    }
    sub.label = static_cast<std::uint16_t>(label);
    const glm::dvec3 c = r.vec3(x, "colour", where);
    sub.colour = glm::vec3(c);
    sub.character = detail::character_from(path, r.string(x, "character", where));
    sub.visible = r.boolean(x, "visible", where);
    sub.permeable = r.boolean(x, "permeable", where);
    sub.opacity = static_cast<float>(r.number(x, "opacity", where));
    sub.ambient = static_cast<float>(r.number(x, "ambient", where));
    sub.diffuse = static_cast<float>(r.number(x, "diffuse", where));
    sub.specular = static_cast<float>(r.number(x, "specular", where));
    sub.specular_exponent = static_cast<float>(r.number(x, "specular_exponent", where));
    sub.center = static_cast<float>(r.number(x, "center", where));
    sub.window = static_cast<float>(r.number(x, "window", where));
    try {
      sub.validate();
    } catch (const Error& e) {
      throw Error(detail::message(path, where, std::string(": ") + e.what()));
    }
    s.substances.push_back(sub);
  }
  const json& cam = r.at(j, "camera", "session");
  s.camera_position = r.vec3(cam, "position", "camera");
  s.camera_focal_point = r.vec3(cam, "focal_point", "camera");
  s.camera_view_up = r.vec3(cam, "view_up", "camera");
  s.camera_parallel_scale = r.number(cam, "parallel_scale", "camera");
  if (!(s.camera_parallel_scale > 0.0)) throw Error(path + ": camera.parallel_scale must be > 0");
  // A camera VTK can use: a direction of view, and an up not along it.
  const glm::dvec3 look = s.camera_focal_point - s.camera_position;
  if (!(glm::length(look) > 1e-9)) throw Error(path + ": camera.position is its focal_point");
  if (!(glm::length(glm::cross(glm::normalize(look), s.camera_view_up)) > 1e-6)) {
    throw Error(path + ": camera.view_up is zero or along the direction of view");
  }
  const json& plane = r.at(j, "plane", "session");
  s.plane_origin = r.vec3(plane, "origin", "plane");
  s.plane_point1 = r.vec3(plane, "point1", "plane");
  s.plane_point2 = r.vec3(plane, "point2", "plane");
  s.clip_enabled = r.boolean(plane, "enabled", "plane");
  if (plane.contains("extent")) {
    s.cut_extent = parse_cut(path + ": plane.extent", r.string(plane, "extent", "plane"));
  }
  // A plane widget's rectangle: two edges from the origin that span an area.
  const glm::dvec3 e1 = s.plane_point1 - s.plane_origin, e2 = s.plane_point2 - s.plane_origin;
  if (!(glm::length(glm::cross(e1, e2)) >
        1e-9 * std::max(1.0, glm::dot(e1, e1) + glm::dot(e2, e2)))) {
    throw Error(path +
                ": plane.origin, point1 and point2 do not span a rectangle (degenerate plane)");
  }
  const json& views = r.at(j, "views", "session");
  s.views_visible = {r.boolean(views, "bsr", "views"), r.boolean(views, "raycast", "views"),
                     r.boolean(views, "surface", "views")};
  if (j.contains("window_level")) {
    const json& wl = r.at(j, "window_level", "session");
    WindowLevel w;
    w.window = r.number(wl, "window", "window_level");
    w.level = r.number(wl, "level", "window_level");
    if (!(w.window > 0.0)) throw Error(path + ": window_level.window must be > 0");
    s.window_level = w;
  }
  if (j.contains("layout")) {
    const std::string name = r.string(j, "layout", "session");
    s.layout = parse_layout(name);
    if (!s.layout) {
      throw Error(path + ": layout '" + name + "' is not comparison or four-up");
    }
  }
  if (j.contains("crosshair")) s.crosshair = r.vec3(j, "crosshair", "session");
  if (j.contains("measurements")) {
    const json& m = r.at(j, "measurements", "session");
    const json& rulers = r.at(m, "rulers", "measurements");
    const json& fiducials = r.at(m, "fiducials", "measurements");
    if (!rulers.is_array() || !fiducials.is_array()) {
      throw Error(path + ": measurements.rulers and .fiducials must be lists");
    }
    if (rulers.size() > 10000 || fiducials.size() > 10000) {
      throw Error(path + ": more than 10000 rulers or fiducials");
    }
    for (std::size_t i = 0; i < rulers.size(); ++i) {
      const std::string where = "rulers[" + std::to_string(i) + "]";
      s.rulers.emplace_back(r.vec3(rulers[i], "a", where), r.vec3(rulers[i], "b", where));
    }
    for (std::size_t i = 0; i < fiducials.size(); ++i) {
      const std::string where = "fiducials[" + std::to_string(i) + "]";
      s.fiducials.emplace_back(r.string(fiducials[i], "name", where),
                               r.vec3(fiducials[i], "at", where));
    }
  }
  if (j.contains("slice_fill")) {
    const double fill = r.number(j, "slice_fill", "session");
    if (!(fill >= 0.0 && fill <= 1.0)) throw Error(path + ": slice_fill is not within 0 .. 1");
    s.slice_fill = static_cast<float>(fill);
  }
  if (j.contains("view_options")) {
    const json& vo = r.at(j, "view_options", "session");
    SessionViewOptions o;
    o.raycast_method = r.string(vo, "raycast_method", "view_options");
    o.blend = r.string(vo, "blend", "view_options");
    o.sample_distance_voxels = r.number(vo, "sample_distance_voxels", "view_options");
    if (!(o.sample_distance_voxels >= 0.1 && o.sample_distance_voxels <= 4.0)) {
      throw Error(path + ": view_options.sample_distance_voxels is not within 0.1 .. 4");
    }
    o.linear_interpolation = r.boolean(vo, "linear_interpolation", "view_options");
    o.marching_cubes = r.boolean(vo, "marching_cubes", "view_options");
    const double smoothing = r.number(vo, "smoothing_iterations", "view_options");
    if (!(smoothing >= 0 && smoothing <= 200 && smoothing == std::floor(smoothing))) {
      throw Error(path + ": view_options.smoothing_iterations is not a whole number 0 .. 200");
    }
    o.smoothing_iterations = static_cast<int>(smoothing);
    s.view_options = o;
  }
  if (j.contains("tracking")) {
    const json& calibration = r.at(r.at(j, "tracking", "session"), "calibration", "tracking");
    if (!calibration.is_object()) throw Error(path + ": tracking.calibration is not an object");
    for (const auto& [prop, rows] : calibration.items()) {
      const std::string where = "tracking.calibration." + io::quote(prop, 40);
      glm::dmat4 m(1.0);
      bool ok = rows.is_array() && rows.size() == 4;
      for (int r4 = 0; ok && r4 < 4; ++r4) {
        const json& row = rows[static_cast<std::size_t>(r4)];
        ok = row.is_array() && row.size() == 4;
        for (int c = 0; ok && c < 4; ++c) {
          ok = row[static_cast<std::size_t>(c)].is_number();
          if (ok) m[c][r4] = row[static_cast<std::size_t>(c)].get<double>();
        }
      }
      if (!ok) throw Error(detail::message(path, where, " is not a 4x4 matrix of numbers"));
      std::string why;
      if (!tracking::pose_from_matrix(m, 0.0, &why, 1e-6).usable()) {
        throw Error(detail::message(path, where, " is not a rigid transform: ") + why);
      }
      s.calibrations[prop] = m;
    }
  }
  return s;
}

}  // namespace

Session load_session(const std::string& path) {
  return io::guard_file(path, [&] { return read_session(path); });
}

}  // namespace bsr::app
