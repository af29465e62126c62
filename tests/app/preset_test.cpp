// Presets: the two shipped ones load and apply by name; a saved preset loads back to the same
// properties; a preset with a value a substance refuses is refused, naming file and rule.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bsr/error.hpp"
#include "bsr_phantom/phantom.hpp"
#include "preset.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;
const fs::path kPresets = fs::path(BSR_RESOURCE_DIR) / "presets";

std::vector<Substance> phantom_substances() {
  const std::int64_t dims[3] = {30, 36, 34};
  return phantom::make_head_scene(dims, glm::dvec3(6.0)).substances;
}

const Substance& by_name(const std::vector<Substance>& s, const std::string& name) {
  for (const auto& x : s) {
    if (x.name == name) return x;
  }
  throw Error("no substance " + name);
}

TEST(Preset, NeuroMrHeadMakesSkinSeeThroughAndKeepsTheLesionWhole) {
  const app::Preset p = app::load_preset((kPresets / "neuro_mr_head.json").string());
  EXPECT_EQ(p.name, "Neuro MR head");
  auto subs = phantom_substances();
  const std::size_t matched = app::apply_preset(p, subs);
  EXPECT_EQ(matched, subs.size());  // every phantom substance has a rule
  EXPECT_FLOAT_EQ(by_name(subs, "skin").opacity, 0.3f);
  EXPECT_FALSE(by_name(subs, "lesion").permeable);
  EXPECT_TRUE(by_name(subs, "skull").permeable);
  for (const auto& s : subs) EXPECT_NO_THROW(s.validate()) << s.name;
}

TEST(Preset, CtLikeCoversEveryFrogTissueThroughItsCatchAll) {
  const app::Preset p = app::load_preset((kPresets / "ct_like.json").string());
  std::vector<Substance> subs(3);
  subs[0].name = "skeleton";
  subs[1].name = "lung";
  subs[2].name = "gall bladder";  // no rule names it: the "" rule applies
  EXPECT_EQ(app::apply_preset(p, subs), 3u);
  EXPECT_FLOAT_EQ(subs[0].opacity, 1.0f);
  EXPECT_FLOAT_EQ(subs[1].opacity, 0.08f);
  EXPECT_FLOAT_EQ(subs[2].opacity, 0.4f);
}

TEST(Preset, SavedPresetLoadsBackTheSameProperties) {
  auto subs = phantom_substances();
  subs[1].opacity = 0.42f;
  subs[1].character = SurfaceCharacter::Rough;
  subs[2].visible = false;
  const fs::path path = fs::temp_directory_path() / "bsr_preset_test.json";
  app::save_preset(app::preset_from("mine", subs), path.string());
  auto fresh = phantom_substances();
  EXPECT_EQ(app::apply_preset(app::load_preset(path.string()), fresh), subs.size());
  for (std::size_t i = 0; i < subs.size(); ++i) {
    EXPECT_EQ(fresh[i].opacity, subs[i].opacity);
    EXPECT_EQ(fresh[i].character, subs[i].character);
    EXPECT_EQ(fresh[i].visible, subs[i].visible);
    EXPECT_EQ(fresh[i].colour, subs[i].colour);
  }
  fs::remove(path);
}

TEST(Preset, BadPresetsRefusedWithFileAndRule) {
  const fs::path path = fs::temp_directory_path() / "bsr_bad_preset.json";
  auto expect = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      app::load_preset(path.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  };
  expect(R"({"bsr_viewer_preset": 1, "name": "x", "substances": [{"match": ["a"], "opacity": 3}]})",
         "substances[0]");
  expect(R"({"bsr_viewer_preset": 2, "name": "x", "substances": []})", "version");
  expect(R"({"bsr_viewer_preset": 1, "name": "x", "substances": [{"match": []}]})", "match");
  expect(
      R"({"bsr_viewer_preset": 1, "name": "x", "substances": [{"match": ["a"], "character": "fuzzy"}]})",
      "fuzzy");
  expect(R"({"bsr_viewer_preset": 1, "name": )", "ends early");
  expect(R"({"bsr_viewer_preset": 1, "name": ]})", "bad JSON at byte");
  fs::remove(path);
}

}  // namespace
}  // namespace bsr::test
