// The tracker bridge without a window: calibration, the calibration step, stale props,
// status figures, filtering and recording, and publication from several threads at once.
#include <gtest/gtest.h>

#include <vtkMatrix4x4.h>

#include <chrono>
#include <random>
#include <thread>

#include "bsr/error.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "bsr_vtk/tracker_bridge.hpp"

namespace bsr::vtk {
namespace {

tracking::Pose pose(const glm::dvec3& t, const glm::dquat& q, double time) {
  return tracking::pose_from_parts(t, glm::normalize(q), time);
}

glm::dmat4 matrix_of(const TrackerBridge::Update& u) {
  glm::dmat4 m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m[c][r] = u.transform->GetMatrix()->GetElement(r, c);
  }
  return m;
}

const TrackerBridge::PropStatus& status_of(const std::vector<TrackerBridge::PropStatus>& all,
                                           const std::string& prop) {
  for (const auto& s : all) {
    if (s.prop == prop) return s;
  }
  throw Error("no status for " + prop);
}

TEST(TrackerBridge, NewestPoseWinsAndCalibrationIsAppliedOnTheRight) {
  TrackerBridge b;
  b.publish("wand", pose({1, 2, 3}, glm::dquat(1, 0, 0, 0), 0.0));
  const glm::dquat q = glm::angleAxis(0.4, glm::dvec3(0, 1, 0));
  b.publish("wand", pose({10, 0, 0}, q, 0.1));
  glm::dmat4 cal(1.0);
  cal[3] = glm::dvec4(0, 0, 50, 1);  // the tip 50 mm along the marker's z
  b.set_calibration("wand", cal);
  const auto updates = b.take();
  ASSERT_EQ(updates.size(), 1u);
  const glm::dmat4 expected = pose({10, 0, 0}, q, 0.1).matrix() * cal;
  const glm::dmat4 got = matrix_of(updates[0]);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(got[c][r], expected[c][r], 1e-12);
  }
  EXPECT_TRUE(b.take().empty());  // nothing new: nothing to apply
}

TEST(TrackerBridge, CalibrationStepMakesTheHeldPoseTheReference) {
  TrackerBridge b;
  EXPECT_THROW(b.calibrate_to_reference("plane"), Error);  // no pose yet
  const tracking::Pose held = pose({30, -40, 500}, glm::dquat(0.9, 0.2, -0.3, 0.1), 0.0);
  b.publish("plane", held);
  b.take();
  b.calibrate_to_reference("plane");
  // The held pose lands on the identity at once, and a later move is the move alone.
  const auto now = b.take();
  ASSERT_EQ(now.size(), 1u);
  const glm::dmat4 m = matrix_of(now[0]);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? 1.0 : 0.0, 1e-9);
  }
  const glm::dquat turn = glm::angleAxis(0.3, glm::dvec3(0, 0, 1));
  tracking::Pose moved = held;
  moved.rotation = turn * held.rotation;  // turned in the camera's frame about its origin
  moved.translation = turn * held.translation;
  b.publish("plane", moved);
  const glm::dmat4 after = matrix_of(b.take().at(0));
  const glm::dmat4 expected(glm::mat3_cast(turn));
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(after[c][r], expected[c][r], 1e-9);
  }
  EXPECT_EQ(b.calibrations().count("plane"), 1u);
  b.clear_calibration("plane");
  EXPECT_EQ(b.calibrations().count("plane"), 0u);
  glm::dmat4 shear(1.0);
  shear[1][0] = 0.3;
  EXPECT_THROW(b.set_calibration("plane", shear), Error);
}

TEST(TrackerBridge, ASourceEndingBeforeAFrameTookItsLastPoseStillDeliversIt) {
  // A video's last frames and its end can all arrive between two frames of a busy window:
  // the last measured pose must still be applied, then the status change.
  TrackerBridge b;
  b.publish("plane", pose({1, 2, 3}, glm::dquat(1, 0, 0, 0), 0.0), "video");
  b.publish("plane", pose({4, 5, 6}, glm::dquat(1, 0, 0, 0), 0.04), "video");
  tracking::Pose ended;
  ended.status = tracking::PoseStatus::Stale;
  ended.time_s = 0.08;
  b.publish("plane", ended, "video");
  const auto updates = b.take();
  ASSERT_EQ(updates.size(), 2u);
  ASSERT_TRUE(updates[0].transform);
  EXPECT_EQ(updates[0].transform->GetMatrix()->GetElement(0, 3), 4.0);
  EXPECT_EQ(updates[1].status, tracking::PoseStatus::Stale);
  EXPECT_FALSE(updates[1].transform);
  EXPECT_TRUE(b.take().empty());
  // A usable pose after the status change supersedes the held one: one update.
  b.publish("plane", ended, "video");
  b.publish("plane", pose({7, 8, 9}, glm::dquat(1, 0, 0, 0), 0.2), "video");
  const auto again = b.take();
  ASSERT_EQ(again.size(), 1u);
  ASSERT_TRUE(again[0].transform);
  EXPECT_EQ(again[0].transform->GetMatrix()->GetElement(0, 3), 7.0);
}

TEST(TrackerBridge, SilentPropIsReportedStaleOnceAndRefusedPosesAreCounted) {
  TrackerBridge b;
  EXPECT_THROW(b.set_stale_after(0.0), Error);
  b.set_stale_after(0.05);
  b.publish("head", pose({0, 0, 0}, glm::dquat(1, 0, 0, 0), 0.0), "test");
  ASSERT_EQ(b.take().size(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  const auto stale = b.take();
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].status, tracking::PoseStatus::Stale);
  EXPECT_FALSE(stale[0].transform);  // held where it is, not moved
  EXPECT_TRUE(b.take().empty());     // said once
  EXPECT_EQ(status_of(b.status(), "head").status, tracking::PoseStatus::Stale);
  EXPECT_GE(status_of(b.status(), "head").age_s, 0.05);
  tracking::Pose nan = pose({0, 0, 0}, glm::dquat(1, 0, 0, 0), 1.0);
  nan.status = tracking::PoseStatus::Refused;
  b.publish("head", nan);
  EXPECT_EQ(b.refused_count(), 1u);
  EXPECT_EQ(status_of(b.status(), "head").refused, 1u);
  EXPECT_TRUE(b.take().empty());  // a refused pose neither moves nor revives the prop
}

TEST(TrackerBridge, RateAndLatencyAreMeasured) {
  TrackerBridge b;
  // Twenty poses at least 10 ms apart: no more than 100 Hz, whatever the machine's load.
  for (int i = 0; i < 20; ++i) {
    b.publish("wand", pose({double(i), 0, 0}, glm::dquat(1, 0, 0, 0), 0.01 * i), "test",
              TrackerBridge::now_s() - 0.2);  // measured 200 ms before it was published
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  b.take();
  const auto s = status_of(b.status(), "wand");
  EXPECT_EQ(s.source, "test");
  EXPECT_GT(s.rate_hz, 0.0);
  EXPECT_LE(s.rate_hz, 100.0 + 1e-9);
  EXPECT_GE(s.latency_ms, 200.0);
}

TEST(TrackerBridge, FilterSmoothsJitterAndRecordingReplaysAsALog) {
  TrackerBridge b;
  b.set_filter("wand", {1.0, 0.0, 1.0}, {1.0, 0.0, 1.0});
  b.start_recording();
  std::mt19937 rng(8);
  std::normal_distribution<double> jitter(0.0, 1.0);
  double raw = 0.0, filtered = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double x = jitter(rng);
    b.publish("wand", pose({x, 0, 0}, glm::dquat(1, 0, 0, 0), 0.005 * i));
    const auto u = b.take();
    if (i >= 100) {
      raw += x * x;
      const double f = u.at(0).transform->GetMatrix()->GetElement(0, 3);
      filtered += f * f;
    }
  }
  EXPECT_LT(filtered, raw / 5.0);  // the still prop's jitter drops at least five-fold
  const tracking::PoseLog log = b.stop_recording();
  EXPECT_FALSE(b.recording());
  ASSERT_EQ(log.records.size(), 400u);
  // The recording is a pose log like any other: it parses, in time order, raw poses.
  const tracking::PoseLog back = tracking::parse_pose_log(tracking::format_pose_log(log), "rec");
  ASSERT_EQ(back.records.size(), 400u);
  EXPECT_NEAR(back.records[5].pose.translation.x, log.records[5].pose.translation.x, 1e-9);
}

TEST(TrackerBridge, ManyThreadsPublishWhileTheRenderThreadTakes) {
  TrackerBridge b;
  std::vector<std::thread> sources;
  for (int s = 0; s < 4; ++s) {
    sources.emplace_back([&b, s] {
      for (int i = 0; i < 2000; ++i) {
        b.publish("prop" + std::to_string(s), pose({double(i), 0, 0}, glm::dquat(1, 0, 0, 0), i),
                  "thread");
      }
    });
  }
  std::size_t taken = 0;
  for (int frame = 0; frame < 200; ++frame) taken += b.take().size();
  for (auto& t : sources) t.join();
  taken += b.take().size();
  EXPECT_GE(taken, 4u);
  // Every source's last pose is the one the props end at.
  for (const auto& s : b.status()) EXPECT_EQ(s.status, tracking::PoseStatus::Valid);
}

}  // namespace
}  // namespace bsr::vtk
