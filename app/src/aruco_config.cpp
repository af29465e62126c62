#include "aruco_config.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "json_reader.hpp"

namespace bsr::app {

namespace {

using nlohmann::json;

std::string beside(const std::string& config, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return file;
  return (std::filesystem::path(config).parent_path() / p).string();
}

int whole(const detail::JsonReader& r, const json& j, const char* key, const std::string& where,
          int lo, int hi) {
  const double x = r.number(j, key, where);
  if (x != std::floor(x) || x < lo || x > hi) {
    throw Error(r.path + ": " + where + "." + key + " must be a whole number " +
                std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<int>(x);
}

tracking::ArucoSourceConfig read_config(const std::string& path) {
  const json j =
      io::parse_json(io::read_text_file(path, "ArUco configuration"), path, "ArUco configuration");
  if (!j.is_object()) throw Error(path + ": not a JSON object");
  const detail::JsonReader r{path};
  tracking::ArucoSourceConfig c;
  const bool camera = j.contains("camera"), video = j.contains("video");
  if (camera == video) throw Error(path + ": give exactly one of 'camera' and 'video'");
  if (camera) c.camera = whole(r, j, "camera", "config", 0, 63);
  if (video) c.video = beside(path, r.string(j, "video", "config"));
  c.intrinsics = beside(path, r.string(j, "intrinsics", "config"));
  if (j.contains("dictionary")) c.aruco.dictionary = r.string(j, "dictionary", "config");
  const json& props = r.at(j, "props", "config");
  if (!props.is_array() || props.empty()) throw Error(path + ": props must be a non-empty list");
  for (std::size_t i = 0; i < props.size(); ++i) {
    const json& p = props[i];
    const std::string where = "props[" + std::to_string(i) + "]";
    tracking::MarkerTarget t;
    t.prop = r.string(p, "prop", where);
    t.first_id = whole(r, p, "id", where, 0, 1023);
    t.marker_length_mm = r.number(p, "length_mm", where);
    if (p.contains("board")) {
      const json& b = p["board"];
      // Each side at most 1024, the largest predefined dictionary's size (ARUCO_ORIGINAL);
      // the tracker checks the product against the dictionary chosen.
      const auto side = [&](const json& x) {
        return x.is_number_integer() && x.get<std::int64_t>() >= 1 && x.get<std::int64_t>() <= 1024;
      };
      if (!b.is_array() || b.size() != 2 || !side(b[0]) || !side(b[1])) {
        throw Error(
            detail::message(path, where, ".board must be [markers_x, markers_y], each 1..1024"));
      }
      t.markers_x = static_cast<int>(b[0].get<std::int64_t>());
      t.markers_y = static_cast<int>(b[1].get<std::int64_t>());
      t.separation_mm = r.number(p, "separation_mm", where);
    }
    c.aruco.targets.push_back(t);
  }
  if (j.contains("filter")) {
    const json& f = j["filter"];
    c.filter.min_cutoff_hz = r.number(f, "min_cutoff_hz", "filter");
    c.filter.beta = r.number(f, "beta", "filter");
    if (!(c.filter.min_cutoff_hz > 0.0) || c.filter.beta < 0.0) {
      throw Error(path + ": filter.min_cutoff_hz must be > 0 and filter.beta >= 0");
    }
  }
  if (j.contains("stale_after_s")) {
    c.stale_after_s = r.number(j, "stale_after_s", "config");
    if (!(c.stale_after_s > 0.0)) throw Error(path + ": stale_after_s must be > 0");
  }
  return c;
}

}  // namespace

tracking::ArucoSourceConfig read_aruco_config(const std::string& path) {
  return io::guard_file(path, [&] { return read_config(path); });
}

}  // namespace bsr::app
