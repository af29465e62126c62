// The stress suite (app/bench/src/stress_*.cpp) as tests: each group of cases is one test,
// and each of its checks must pass its bound. The checks that fail by measurement today are
// named below; they are left out of their group's test and asserted by their own test, which
// CTest registers WILL_FAIL (tests/CMakeLists.txt) until the accuracy issue's anisotropic
// normals remove them: it then passes, CTest reports it as failing, and the list here and the
// registration go.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <set>
#include <string>

#include "stress_support.hpp"

namespace bsr::app {
namespace {

// The normal-error bound (mean under 3, 95th under 7 degrees) at z/x 5 and 8: 3.20 / 12.4
// degrees at z/x 5 and 2.96 / 9.01 at z/x 8 (tests/app/stress.cmake says why).
const std::set<std::string>& known_failures() {
  static const std::set<std::string> k = {"anisotropy z/x 5.0, zoom 1-8x: normal error mean, deg",
                                          "anisotropy z/x 5.0, zoom 1-8x: normal error 95th, deg",
                                          "anisotropy z/x 8.0, zoom 1-8x: normal error 95th, deg"};
  return k;
}

// Every check of the report passes, but the known failures, which are not counted; none is
// skipped. Returns how many were checked.
std::size_t expect_passes(const Report& r) {
  std::size_t checked = 0;
  for (const StressRow& row : r.rows()) {
    if (row.result == "INFO" || known_failures().count(row.name)) continue;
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
  bool measures_known_failures = false;  // they must still be among its rows
};

// Named in the test list by its name, not its bytes.
void PrintTo(const Group& g, std::ostream* os) { *os << g.name; }

class Stress : public ::testing::TestWithParam<Group> {};

TEST_P(Stress, EveryCheckPassesItsBound) {
  Report r;
  GetParam().run(r);
  EXPECT_GT(expect_passes(r), 0u);
  if (!GetParam().measures_known_failures) return;
  for (const std::string& name : known_failures()) {
    EXPECT_TRUE(std::any_of(r.rows().begin(), r.rows().end(), [&](const StressRow& row) {
      return row.name == name;
    })) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Groups, Stress,
    ::testing::Values(Group{"RotationDrift", [](Report& r) { rotation_drift(r, false); }},
                      Group{"AnisotropyAndZoomOutsideTheKnownFailures",
                            [](Report& r) { anisotropy_and_zoom(r, false); }, true},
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

// Registered WILL_FAIL: fails today by measurement, on purpose not loosened.
TEST(StressKnownFailures, AnisotropicNormalsWithinTheBound) {
  Report r;
  anisotropy_and_zoom(r, false);
  std::size_t found = 0;
  for (const StressRow& row : r.rows()) {
    if (!known_failures().count(row.name)) continue;
    ++found;
    EXPECT_EQ(row.result, "PASS") << row.name << ": " << row.measured << " (" << row.bound << ")";
  }
  EXPECT_EQ(found, known_failures().size());
}

}  // namespace
}  // namespace bsr::app
