#include "preset.hpp"

#include <algorithm>
#include <cctype>

#include "atomic_file.hpp"
#include "bsr_io/file_gate.hpp"
#include "json_reader.hpp"

namespace bsr::app {

namespace {

using nlohmann::json;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool matches(const PresetRule& rule, const std::string& name) {
  const std::string n = lower(name);
  return std::any_of(rule.match.begin(), rule.match.end(),
                     [&](const std::string& m) { return n.find(lower(m)) != std::string::npos; });
}

void apply_rule(const PresetRule& r, Substance& s) {
  if (r.colour) s.colour = *r.colour;
  if (r.character) s.character = *r.character;
  if (r.visible) s.visible = *r.visible;
  if (r.permeable) s.permeable = *r.permeable;
  if (r.opacity) s.opacity = *r.opacity;
  if (r.ambient) s.ambient = *r.ambient;
  if (r.diffuse) s.diffuse = *r.diffuse;
  if (r.specular) s.specular = *r.specular;
  if (r.specular_exponent) s.specular_exponent = *r.specular_exponent;
  if (r.center) s.center = *r.center;
  if (r.window) s.window = *r.window;
}

Preset read_preset(const std::string& path) {
  const json j = io::parse_json(io::read_text_file(path, "preset"), path, "preset");
  if (!j.is_object() || !j.contains("bsr_viewer_preset")) {
    throw Error(path + ": not a bsr-viewer preset (no 'bsr_viewer_preset' version)");
  }
  detail::check_version(path, j["bsr_viewer_preset"], Preset::kVersion, "preset");
  const detail::JsonReader r{path};
  Preset p;
  p.name = r.string(j, "name", "preset");
  if (j.contains("description")) p.description = r.string(j, "description", "preset");
  const json& rules = r.at(j, "substances", "preset");
  if (!rules.is_array()) throw Error(path + ": substances is not a list");
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const json& x = rules[i];
    const std::string where = "substances[" + std::to_string(i) + "]";
    PresetRule rule;
    const json& m = r.at(x, "match", where);
    if (!m.is_array() || m.empty())
      throw Error(detail::message(path, where, ".match is not a list of names"));
    for (const auto& name : m) {
      if (!name.is_string()) throw Error(detail::message(path, where, ".match holds a non-string"));
      rule.match.push_back(name.get<std::string>());
    }
    auto num = [&](const char* key, std::optional<float>& out) {
      if (x.contains(key)) out = static_cast<float>(r.number(x, key, where));
    };
    auto flag = [&](const char* key, std::optional<bool>& out) {
      if (x.contains(key)) out = r.boolean(x, key, where);
    };
    if (x.contains("colour")) rule.colour = glm::vec3(r.vec3(x, "colour", where));
    if (x.contains("character")) {
      rule.character = detail::character_from(path, r.string(x, "character", where));
    }
    flag("visible", rule.visible);
    flag("permeable", rule.permeable);
    num("opacity", rule.opacity);
    num("ambient", rule.ambient);
    num("diffuse", rule.diffuse);
    num("specular", rule.specular);
    num("specular_exponent", rule.specular_exponent);
    num("center", rule.center);
    num("window", rule.window);
    // A rule must be one a substance accepts: check it on a default substance.
    Substance probe;
    probe.name = "probe";
    probe.label = 1;
    apply_rule(rule, probe);
    try {
      probe.validate();
    } catch (const Error& e) {
      throw Error(detail::message(path, where, std::string(": ") + e.what()));
    }
    p.rules.push_back(std::move(rule));
  }
  return p;
}

}  // namespace

Preset load_preset(const std::string& path) {
  return io::guard_file(path, [&] { return read_preset(path); });
}

void save_preset(const Preset& p, const std::string& path) {
  json j;
  j["bsr_viewer_preset"] = Preset::kVersion;
  j["name"] = p.name;
  j["description"] = p.description;
  json rules = json::array();
  for (const PresetRule& r : p.rules) {
    json x;
    x["match"] = r.match;
    if (r.colour) x["colour"] = {r.colour->r, r.colour->g, r.colour->b};
    if (r.character) x["character"] = to_string(*r.character);
    if (r.visible) x["visible"] = *r.visible;
    if (r.permeable) x["permeable"] = *r.permeable;
    if (r.opacity) x["opacity"] = *r.opacity;
    if (r.ambient) x["ambient"] = *r.ambient;
    if (r.diffuse) x["diffuse"] = *r.diffuse;
    if (r.specular) x["specular"] = *r.specular;
    if (r.specular_exponent) x["specular_exponent"] = *r.specular_exponent;
    if (r.center) x["center"] = *r.center;
    if (r.window) x["window"] = *r.window;
    rules.push_back(x);
  }
  j["substances"] = rules;
  write_file_atomically(path, j.dump(2) + "\n");
}

Preset preset_from(const std::string& name, const std::vector<Substance>& substances) {
  Preset p;
  p.name = name;
  p.description = "saved from bsr-viewer";
  for (const Substance& s : substances) {
    PresetRule r;
    r.match = {s.name};
    r.colour = s.colour;
    r.character = s.character;
    r.visible = s.visible;
    r.permeable = s.permeable;
    r.opacity = s.opacity;
    r.ambient = s.ambient;
    r.diffuse = s.diffuse;
    r.specular = s.specular;
    r.specular_exponent = s.specular_exponent;
    r.center = s.center;
    r.window = s.window;
    p.rules.push_back(std::move(r));
  }
  return p;
}

std::size_t apply_preset(const Preset& preset, std::vector<Substance>& substances) {
  std::size_t matched = 0;
  for (Substance& s : substances) {
    for (const PresetRule& r : preset.rules) {
      if (!matches(r, s.name)) continue;
      apply_rule(r, s);
      ++matched;
      break;
    }
  }
  return matched;
}

}  // namespace bsr::app
