#include "session.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bsr/error.hpp"

namespace bsr::app {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

const char* character_name(SurfaceCharacter c) { return to_string(c); }

SurfaceCharacter character_from(const std::string& path, const std::string& s) {
  for (auto c : {SurfaceCharacter::Rough, SurfaceCharacter::Normal, SurfaceCharacter::Smooth}) {
    if (s == to_string(c)) return c;
  }
  throw Error(path + ": surface character '" + s + "' is not rough, normal or smooth");
}

// Reading with the field's name in every error.
struct Reader {
  const std::string& path;

  const json& at(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) {
      throw Error(path + ": " + where + " has no '" + key + "'");
    }
    return j.at(key);
  }
  double number(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_number()) throw Error(path + ": " + where + "." + key + " is not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw Error(path + ": " + where + "." + key + " is not finite");
    return x;
  }
  bool boolean(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_boolean()) throw Error(path + ": " + where + "." + key + " is not true or false");
    return v.get<bool>();
  }
  std::string string(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_string()) throw Error(path + ": " + where + "." + key + " is not a string");
    return v.get<std::string>();
  }
  glm::dvec3 vec3(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array() || v.size() != 3) {
      throw Error(path + ": " + where + "." + key + " is not three numbers");
    }
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        throw Error(path + ": " + where + "." + key + " is not three finite numbers");
      }
      out[i] = v[i].get<double>();
    }
    return out;
  }
};

}  // namespace

void save_session(const Session& s, const std::string& path) {
  json j;
  j["bsr_viewer_session"] = Session::kVersion;
  json scene;
  scene["phantom"] = s.scene.phantom;
  scene["labels"] = s.scene.files.empty() ? "" : s.scene.files[0];
  scene["intensity"] = s.scene.intensity;
  scene["colours"] = s.scene.colours;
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
                    {"character", character_name(x.character)},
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
                {"enabled", s.clip_enabled}};
  j["views"] = {{"bsr", s.views_visible[0]},
                {"raycast", s.views_visible[1]},
                {"surface", s.views_visible[2]}};

  const fs::path target(path);
  const fs::path tmp =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write the session (" + tmp.string() + ")");
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path + ": writing the session failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot replace the session file: " + ec.message());
  }
}

Session load_session(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the session file");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    // nlohmann's message names the byte; a file cut short fails at its end.
    const bool at_end = e.byte >= text.str().size();
    throw Error(path + ": not a valid session (" +
                (at_end ? std::string("the file ends early: truncated?")
                        : "bad JSON at byte " + std::to_string(e.byte)) +
                ")");
  }
  const Reader r{path};
  if (!j.is_object() || !j.contains("bsr_viewer_session")) {
    throw Error(path + ": not a bsr-viewer session (no 'bsr_viewer_session' version)");
  }
  if (!j["bsr_viewer_session"].is_number_integer() ||
      j["bsr_viewer_session"].get<int>() != Session::kVersion) {
    throw Error(path + ": session version " + j["bsr_viewer_session"].dump() + " is not " +
                std::to_string(Session::kVersion));
  }
  Session s;
  const json& scene = r.at(j, "scene", "session");
  s.scene.phantom = r.boolean(scene, "phantom", "scene");
  const std::string labels = r.string(scene, "labels", "scene");
  if (!labels.empty()) s.scene.files = {labels};
  s.scene.intensity = r.string(scene, "intensity", "scene");
  s.scene.colours = r.string(scene, "colours", "scene");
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
      throw Error(path + ": " + where + ".label is not a label value 0..65535");
    }
    sub.label = static_cast<std::uint16_t>(label);
    const glm::dvec3 c = r.vec3(x, "colour", where);
    sub.colour = glm::vec3(c);
    sub.character = character_from(path, r.string(x, "character", where));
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
      throw Error(path + ": " + where + ": " + e.what());
    }
    s.substances.push_back(sub);
  }
  const json& cam = r.at(j, "camera", "session");
  s.camera_position = r.vec3(cam, "position", "camera");
  s.camera_focal_point = r.vec3(cam, "focal_point", "camera");
  s.camera_view_up = r.vec3(cam, "view_up", "camera");
  s.camera_parallel_scale = r.number(cam, "parallel_scale", "camera");
  if (!(s.camera_parallel_scale > 0.0)) throw Error(path + ": camera.parallel_scale must be > 0");
  const json& plane = r.at(j, "plane", "session");
  s.plane_origin = r.vec3(plane, "origin", "plane");
  s.plane_point1 = r.vec3(plane, "point1", "plane");
  s.plane_point2 = r.vec3(plane, "point2", "plane");
  s.clip_enabled = r.boolean(plane, "enabled", "plane");
  const json& views = r.at(j, "views", "session");
  s.views_visible = {r.boolean(views, "bsr", "views"), r.boolean(views, "raycast", "views"),
                     r.boolean(views, "surface", "views")};
  return s;
}

}  // namespace bsr::app
