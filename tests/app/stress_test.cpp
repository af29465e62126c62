// The stress suite (app/bench/src/stress_*.cpp) as tests: each group of cases is one test,
// and each of its checks must pass its bound.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <ostream>
#include <string>

#include "stress_support.hpp"

namespace bsr::app {
namespace {

// Every check of the report passes; none is skipped. Returns how many were checked.
std::size_t expect_passes(const Report& r) {
  std::size_t checked = 0;
  for (const StressRow& row : r.rows()) {
    if (row.result == "INFO") continue;
    EXPECT_EQ(row.result, "PASS") << row.name << ": " << row.measured << " (" << row.bound << ")";
    ++checked;
  }
  return checked;
}

// The groups with bounded checks, each a test; a group's full run (`quick` off), as
// `bsr-bench stress` runs it.
struct Group {
  const char* name;
  std::function<void(Report&)> run;
};

// Named in the test list by its name, not its bytes.
void PrintTo(const Group& g, std::ostream* os) { *os << g.name; }

class Stress : public ::testing::TestWithParam<Group> {};

TEST_P(Stress, EveryCheckPassesItsBound) {
  Report r;
  GetParam().run(r);
  EXPECT_GT(expect_passes(r), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Groups, Stress,
    ::testing::Values(Group{"RotationDrift", [](Report& r) { rotation_drift(r, false); }},
                      Group{"AnisotropyAndZoom", [](Report& r) { anisotropy_and_zoom(r, false); }},
                      Group{"DegenerateClips", [](Report& r) { degenerate_clips(r); }},
                      Group{"Determinism", [](Report& r) { determinism(r, false); }},
                      Group{"CompositingPrecision", [](Report& r) { compositing_precision(r); }},
                      Group{"Extremes", [](Report& r) { extremes(r, false); }},
                      Group{"TrackerInput", [](Report& r) { tracker_input(r); }}),
    [](const ::testing::TestParamInfo<Group>& p) { return std::string(p.param.name); });

// The operator's own error on exact planes: figures that explain the anisotropy rows, with no
// bound of their own (INFO); each is measured and finite, at z/x 1, 2.5, 5 and 8.
TEST(StressGroups, PlanarFloorIsMeasured) {
  Report r;
  planar_floor(r, false);
  EXPECT_EQ(expect_passes(r), 0u);
  EXPECT_EQ(r.rows().size(), 8u);
  for (const StressRow& row : r.rows()) {
    EXPECT_EQ(row.result, "INFO") << row.name;
    EXPECT_TRUE(std::isfinite(row.measured)) << row.name;
  }
}

}  // namespace
}  // namespace bsr::app
