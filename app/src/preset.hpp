#pragma once
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"

namespace bsr::app {

// A named set of Table 1 properties for substances matched by name: the first rule one of
// whose `match` strings occurs in a substance's name (case-insensitive; "" matches any) sets
// the properties it lists and leaves the others as they were.
struct PresetRule {
  std::vector<std::string> match;
  std::optional<glm::vec3> colour;
  std::optional<SurfaceCharacter> character;
  std::optional<bool> visible, permeable;
  std::optional<float> opacity, ambient, diffuse, specular, specular_exponent, center, window;
};

struct Preset {
  static constexpr int kVersion = 1;
  std::string name;
  std::string description;
  std::vector<PresetRule> rules;
};

// Throws bsr::Error naming the file and the first thing wrong (not JSON, another version, a
// mistyped field, a value a substance would refuse).
Preset load_preset(const std::string& path);
// Written atomically (temporary file, then rename). Throws bsr::Error naming the file.
void save_preset(const Preset& preset, const std::string& path);
// One rule per substance, matching its exact name, with every property.
Preset preset_from(const std::string& name, const std::vector<Substance>& substances);
// The substances with the preset's rules applied; how many matched a rule.
std::size_t apply_preset(const Preset& preset, std::vector<Substance>& substances);

}  // namespace bsr::app
