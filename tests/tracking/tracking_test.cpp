// The tracking layer without a device: pose checks, the One Euro filter, pose logs and their
// replay, SpaceMouse reports and rate control (through synthesized report bytes).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_tracking/one_euro_filter.hpp"
#include "bsr_tracking/pose.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "bsr_tracking/spacemouse.hpp"
#include "bsr_tracking/spacemouse_source.hpp"

namespace bsr::tracking {
namespace {

glm::dmat4 rigid(double angle, const glm::dvec3& axis, const glm::dvec3& t) {
  glm::dmat4 m(glm::mat3_cast(glm::angleAxis(angle, glm::normalize(axis))));
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

TEST(Pose, RefusesWhatIsNotAPoseAndRepairsDrift) {
  std::string why;
  EXPECT_EQ(pose_from_matrix(rigid(0.3, {1, 2, 3}, {4, 5, 6}), 0.0, &why).status,
            PoseStatus::Valid);
  glm::dmat4 nan = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  nan[1][2] = std::nan("");
  EXPECT_EQ(pose_from_matrix(nan, 0.0, &why).status, PoseStatus::Refused);
  EXPECT_NE(why.find("not finite"), std::string::npos);
  glm::dmat4 inf = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  inf[3][0] = INFINITY;
  EXPECT_EQ(pose_from_matrix(inf, 0.0, &why).status, PoseStatus::Refused);
  glm::dmat4 mirror = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  mirror[0] = -mirror[0];
  EXPECT_EQ(pose_from_matrix(mirror, 0.0, &why).status, PoseStatus::Refused);
  EXPECT_NE(why.find("reflection"), std::string::npos);
  glm::dmat4 singular = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  singular[2] = glm::dvec4(0.0);
  EXPECT_EQ(pose_from_matrix(singular, 0.0, &why).status, PoseStatus::Refused);
  glm::dmat4 sheared = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  sheared[0] += 0.5 * sheared[1];
  EXPECT_EQ(pose_from_matrix(sheared, 0.0, &why).status, PoseStatus::Refused);
  // A small drift is repaired to the nearest rotation, not refused.
  glm::dmat4 drift = rigid(0.3, {1, 2, 3}, {4, 5, 6});
  drift[0] *= 1.001;
  const Pose p = pose_from_matrix(drift, 0.0, &why);
  EXPECT_EQ(p.status, PoseStatus::Repaired);
  EXPECT_NEAR(glm::length(p.rotation), 1.0, 1e-12);
  EXPECT_EQ(pose_from_parts({0, 0, 0}, glm::dquat(2.0, 0, 0, 0), 0.0).status, PoseStatus::Refused);
}

TEST(OneEuro, StillJitterDropsFiveFoldAndAStepIsFollowedWithin100ms) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);  // mm
  OneEuroPoseFilter f;
  double raw_var = 0.0, filtered_var = 0.0;
  const int n = 2000;  // 10 s at 200 Hz
  for (int i = 0; i < n; ++i) {
    Pose p = pose_from_parts({10 + noise(rng), 20, 30}, glm::dquat(1, 0, 0, 0), i / 200.0);
    const Pose out = f.filter(p);
    if (i > 400) {
      raw_var += (p.translation.x - 10) * (p.translation.x - 10);
      filtered_var += (out.translation.x - 10) * (out.translation.x - 10);
    }
  }
  std::printf("jitter std: raw %.3f mm, filtered %.3f mm\n", std::sqrt(raw_var / (n - 401)),
              std::sqrt(filtered_var / (n - 401)));
  EXPECT_LT(std::sqrt(filtered_var), std::sqrt(raw_var) / 5.0);
  // A 50 mm step: within 100 ms the estimate has covered 90 % of it.
  double t = n / 200.0;
  Pose out;
  for (int i = 0; i < 20; ++i, t += 1.0 / 200.0) {
    out = f.filter(pose_from_parts({60, 20, 30}, glm::dquat(1, 0, 0, 0), t));
  }
  EXPECT_GT(out.translation.x, 10 + 0.9 * 50) << "after 100 ms at 200 Hz";
}

TEST(OneEuro, ZeroTimeStepAndMillionUpdatesStayFinite) {
  OneEuroPoseFilter f;
  const Pose a = pose_from_parts({1, 2, 3}, glm::angleAxis(0.2, glm::dvec3(0, 0, 1)), 1.0);
  f.filter(a);
  const Pose same_time = f.filter(pose_from_parts({5, 5, 5}, glm::dquat(1, 0, 0, 0), 1.0));
  EXPECT_TRUE(std::isfinite(same_time.translation.x));
  EXPECT_TRUE(std::isfinite(same_time.rotation.w));
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const glm::dquat q = glm::angleAxis(0.001 * i, glm::normalize(glm::dvec3(1, 1, 0)));
    const Pose out = f.filter(pose_from_parts({0, 0, 0}, i % 2 ? q : -q, 2.0 + i * 1e-3));
    worst = std::max(worst, std::abs(glm::length(out.rotation) - 1.0));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(PoseLog, RoundTripsAndReplaysAtItsOwnTiming) {
  PoseLog log;
  for (int i = 0; i < 5; ++i) {
    log.records.push_back(
        {"head", pose_from_parts({double(i), 0, 0}, glm::dquat(1, 0, 0, 0), 10.0 + 0.1 * i)});
  }
  log.records.push_back({"wand", pose_from_parts({0, 0, 0}, glm::dquat(1, 0, 0, 0), 10.45)});
  const PoseLog back = parse_pose_log(format_pose_log(log), "log.csv");
  ASSERT_EQ(back.records.size(), log.records.size());
  EXPECT_EQ(back.records[3].pose.translation.x, 3.0);
  EXPECT_EQ(back.records[5].prop, "wand");
  PoseReplay replay(back, 0.3);
  replay.start(100.0);
  EXPECT_EQ(replay.poll(100.0).size(), 1u);   // t = 0
  EXPECT_EQ(replay.poll(100.25).size(), 2u);  // 0.1, 0.2
  EXPECT_EQ(replay.poll(100.5).size(), 3u);   // 0.3, 0.4, wand 0.45
  EXPECT_TRUE(replay.finished());
  EXPECT_FALSE(replay.stale("head", 100.6));
  EXPECT_TRUE(replay.stale("head", 101.0));
  EXPECT_TRUE(replay.stale("plane", 100.6));  // never seen
}

TEST(PoseLog, BadLogsRefusedByLine) {
  const std::string header = "time_s,prop,tx,ty,tz,qw,qx,qy,qz,status\n";
  auto refused = [](const std::string& text, const std::string& needle) {
    try {
      parse_pose_log(text, "log.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("", "empty");
  refused("t,p\n", "header");
  refused(header + "1,head,0,0,0,1,0,0\n", "log.csv:2: 8 fields, expected 10");
  refused(header + "1,head,x,0,0,1,0,0,0,valid\n", "'x' is not a number");
  refused(header + "2,head,0,0,0,1,0,0,0,valid\n1,head,0,0,0,1,0,0,0,valid\n",
          "log.csv:3: time goes back");
  refused(header + "1,head,0,0,0,1,0,0,0,happy\n", "unknown status");
  // A NaN pose is kept as refused, never as a pose to apply.
  const PoseLog l = parse_pose_log(header + "1,head,nan,0,0,1,0,0,0,valid\n", "log.csv");
  EXPECT_EQ(l.records[0].pose.status, PoseStatus::Refused);
}

std::vector<std::uint8_t> report(std::uint8_t id, std::initializer_list<int> values) {
  std::vector<std::uint8_t> r{id};
  for (int v : values) {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    r.push_back(static_cast<std::uint8_t>(u & 0xff));
    r.push_back(static_cast<std::uint8_t>(u >> 8));
  }
  return r;
}

TEST(SpaceMouse, IdsModelsAndBothReportLayouts) {
  EXPECT_TRUE(is_spacemouse_id(0x256f, 0xc635));
  EXPECT_TRUE(is_spacemouse_id(0x046d, 0xc626));
  EXPECT_TRUE(is_spacemouse_id(0x046d, 0xc62b));
  EXPECT_FALSE(is_spacemouse_id(0x046d, 0xc62a));
  EXPECT_FALSE(is_spacemouse_id(0x046d, 0xc52b));
  const SpaceMouseModel* old = find_spacemouse_model(0x046d, 0xc626);
  const SpaceMouseModel* modern = find_spacemouse_model(0x256f, 0xc652);
  ASSERT_TRUE(old && modern);
  SpaceMouseState s;
  // Old layout: report 1 translation, 2 rotation, 3 buttons (7, 7 and 3 bytes).
  const auto t = report(1, {100, -200, 300});
  const auto r = report(2, {-5, 6, -7});
  EXPECT_TRUE(apply_report(*old, t.data(), t.size(), s));
  EXPECT_TRUE(apply_report(*old, r.data(), r.size(), s));
  EXPECT_EQ(s.axes, (std::array<int, 6>{100, -200, 300, -5, 6, -7}));
  const std::uint8_t buttons[] = {3, 0x02, 0x00};
  EXPECT_TRUE(apply_report(*old, buttons, sizeof buttons, s));
  EXPECT_EQ(s.buttons, 2u);
  EXPECT_TRUE(s.changed_buttons);
  // New layout: one 13-byte report 1.
  SpaceMouseState n;
  const auto both = report(1, {1, 2, 3, 4, 5, 6});
  EXPECT_TRUE(apply_report(*modern, both.data(), both.size(), n));
  EXPECT_EQ(n.axes, (std::array<int, 6>{1, 2, 3, 4, 5, 6}));
  // Beyond +-350: clamped.
  const auto big = report(1, {32000, -32000, 351, 0, 0, 0});
  EXPECT_TRUE(apply_report(*modern, big.data(), big.size(), n));
  EXPECT_EQ(n.axes[0], 350);
  EXPECT_EQ(n.axes[1], -350);
  EXPECT_EQ(n.axes[2], 350);
  // Short, unknown and oversized reports: ignored, state untouched.
  const SpaceMouseState before = n;
  const auto short_one = report(1, {1, 2});
  EXPECT_FALSE(apply_report(*modern, short_one.data(), short_one.size(), n));
  const auto unknown = report(9, {1, 2, 3});
  EXPECT_FALSE(apply_report(*modern, unknown.data(), unknown.size(), n));
  std::vector<std::uint8_t> huge(65, 1);
  EXPECT_FALSE(apply_report(*modern, huge.data(), huge.size(), n));
  EXPECT_FALSE(apply_report(*modern, nullptr, 0, n));
  EXPECT_EQ(n.axes, before.axes);
}

// Every model's row against pyspacemouse's devices.toml, written out here on its own: the
// report ("channel") and first byte of each axis (little-endian int16), in its order x y z,
// then the rotations about x, y and z. Its rows differ only in layout.
struct PublishedModel {
  std::uint16_t vendor;
  std::uint16_t product;
  std::array<std::pair<std::uint8_t, std::size_t>, 6> at;  // report id, first byte
};
constexpr std::array<std::pair<std::uint8_t, std::size_t>, 6> kTwoReports{
    {{1, 1}, {1, 3}, {1, 5}, {2, 1}, {2, 3}, {2, 5}}};
constexpr std::array<std::pair<std::uint8_t, std::size_t>, 6> kOneReport{
    {{1, 1}, {1, 3}, {1, 5}, {1, 7}, {1, 9}, {1, 11}}};
const PublishedModel kPublished[] = {
    {0x046d, 0xc625, kTwoReports},
    {0x046d, 0xc626, kTwoReports},
    {0x046d, 0xc627, kTwoReports},
    {0x046d, 0xc629, kTwoReports},
    {0x046d, 0xc62b, kTwoReports},
    {0x256f, 0xc62e, kOneReport},
    {0x256f, 0xc632, kOneReport},
    {0x256f, 0xc633, kOneReport},
    {0x256f, 0xc635, kTwoReports},
    {0x256f, 0xc638, kOneReport},
    {0x256f, 0xc63a, kOneReport},
    {0x256f, 0xc641, kTwoReports},
    {0x256f, 0xc652, kOneReport},
    // In spacenavd's device list only; the SpaceNavigator's layout.
    {0x046d, 0xc628, kTwoReports}};

TEST(SpaceMouse, EveryModelsRowFollowsItsPublishedLayoutAndTheZUpFrame) {
  // The HID frame (+x right, +y toward the user, +z down) to the viewer's (+y away, +z up) is
  // the half turn about x. A translation maps by it; an angular velocity, a pseudovector,
  // maps by det(R) R, the same for a rotation.
  const glm::dmat3 half_turn(1, 0, 0, 0, -1, 0, 0, 0, -1);
  ASSERT_EQ(known_spacemouse_models().size(), std::size(kPublished));
  for (const PublishedModel& pub : kPublished) {
    const SpaceMouseModel* model = find_spacemouse_model(pub.vendor, pub.product);
    ASSERT_TRUE(model) << std::hex << pub.vendor << ":" << pub.product;
    EXPECT_NE(std::string(model->source), "") << model->name;
    const bool single = pub.at[3].first == 1;
    EXPECT_EQ(model->single_report, single) << model->name;
    for (std::size_t hid_axis = 0; hid_axis < 6; ++hid_axis) {
      // Both of the layout's reports, the axis deflected by 200 of 350, the rest at rest.
      std::vector<std::vector<std::uint8_t>> reports;
      for (std::uint8_t id = 1; id <= (single ? 1 : 2); ++id) {
        std::vector<std::uint8_t> r(single ? 13 : 7, 0);
        r[0] = id;
        if (pub.at[hid_axis].first == id) {
          const auto u = static_cast<std::uint16_t>(std::int16_t{200});
          r[pub.at[hid_axis].second] = static_cast<std::uint8_t>(u & 0xff);
          r[pub.at[hid_axis].second + 1] = static_cast<std::uint8_t>(u >> 8);
        }
        reports.push_back(r);
      }
      SpaceMouseIntegrator m(*model);
      for (const auto& r : reports)
        ASSERT_TRUE(m.on_report(r.data(), r.size(), 0.0)) << model->name;
      glm::dvec3 e(0.0);
      e[static_cast<int>(hid_axis % 3)] = 1.0;
      const glm::dvec3 expected = half_turn * e;  // det(half_turn) = 1
      const std::array<double, 6> v = m.velocity();
      const glm::dvec3 got =
          hid_axis < 3 ? glm::dvec3(v[0], v[1], v[2]) : glm::dvec3(v[3], v[4], v[5]);
      const glm::dvec3 other =
          hid_axis < 3 ? glm::dvec3(v[3], v[4], v[5]) : glm::dvec3(v[0], v[1], v[2]);
      EXPECT_GT(glm::dot(got, expected), 0.0) << model->name << " axis " << hid_axis;
      EXPECT_NEAR(glm::length(got - glm::dot(got, expected) * expected), 0.0, 1e-12)
          << model->name << " axis " << hid_axis;
      EXPECT_EQ(other, glm::dvec3(0.0)) << model->name << " axis " << hid_axis;
    }
  }
  // A device the table does not list takes its vendor's usual layout, in the same frame.
  const SpaceMouseModel newer = unlisted_spacemouse_model(0x256f, 0xc6ff);
  const SpaceMouseModel older = unlisted_spacemouse_model(0x046d, 0xc603);
  EXPECT_TRUE(newer.single_report);
  EXPECT_FALSE(older.single_report);
  const SpaceMouseModel* navigator = find_spacemouse_model(0x046d, 0xc626);
  EXPECT_EQ(newer.sign, navigator->sign);
  EXPECT_EQ(older.axis, navigator->axis);
}

TEST(SpaceMouse, RateControlDeadZoneTimeoutAndUnplug) {
  const SpaceMouseModel* modern = find_spacemouse_model(0x256f, 0xc652);
  ASSERT_TRUE(modern);
  SpaceMouseIntegrator m(*modern);
  // Inside the dead zone: the prop stays put.
  const auto rest = report(1, {5, -8, 3, 2, 0, -4});
  m.on_report(rest.data(), rest.size(), 0.0);
  m.advance(0.0);
  Pose p = m.advance(0.04);
  EXPECT_EQ(p.translation, glm::dvec3(0.0));
  // Full deflection on x for one second of 10 ms frames, a report every 20 ms: 120 mm.
  const auto push = report(1, {350, 0, 0, 0, 0, 0});
  double t = 0.04;
  for (int i = 1; i <= 100; ++i) {
    t += 0.01;
    if (i % 2 == 1) m.on_report(push.data(), push.size(), t);
    p = m.advance(t);
  }
  EXPECT_NEAR(p.translation.x, 120.0, 1e-6);
  EXPECT_EQ(p.status, PoseStatus::Valid);
  // Reports stop (the cap is still held? the device went quiet): past the timeout, no motion.
  const double x = p.translation.x;
  for (int i = 0; i < 50; ++i) {
    t += 0.01;
    p = m.advance(t);
  }
  EXPECT_LT(p.translation.x - x, 120.0 * 0.26 + 1e-9);  // at most the timeout's worth
  const double held = p.translation.x;
  p = m.advance(t + 0.5);
  EXPECT_EQ(p.translation.x, held);
  EXPECT_EQ(p.status, PoseStatus::Stale);
  // Unplugged mid-motion: velocity zero at once, the prop marked lost.
  m.on_report(push.data(), push.size(), t + 1.0);
  m.on_disconnect();
  p = m.advance(t + 1.01);
  EXPECT_EQ(p.translation.x, held);
  EXPECT_EQ(p.status, PoseStatus::Lost);
  EXPECT_EQ(m.velocity()[0], 0.0);
  // A stall of a second does not jump: dt is clamped.
  SpaceMouseIntegrator j(*modern);
  j.on_report(push.data(), push.size(), 0.0);
  j.advance(0.0);
  j.on_report(push.data(), push.size(), 1.0);
  const Pose after_stall = j.advance(1.0);
  EXPECT_LE(after_stall.translation.x, 120.0 * 0.05 + 1e-9);
}

// A HID layer with scripted devices: each open() hands out the next script; a script is a
// list of reads (bytes, or empty for "nothing waiting"), and -1 after its end (unplugged).
class FakeBackend : public HidBackend {
 public:
  struct Script {
    std::vector<std::vector<std::uint8_t>> reads;
    bool unplug_at_end = true;
  };
  std::vector<HidDeviceInfo> devices;
  std::vector<Script> scripts;
  std::size_t opened = 0;

  std::vector<HidDeviceInfo> enumerate() override { return devices; }
  std::unique_ptr<HidDevice> open(const HidDeviceInfo&) override {
    if (opened >= scripts.size()) return nullptr;
    return std::make_unique<Device>(scripts[opened++]);
  }

 private:
  class Device : public HidDevice {
   public:
    explicit Device(Script s) : s_(std::move(s)) {}
    int read(std::uint8_t* buffer, std::size_t size, int) override {
      if (next_ >= s_.reads.size()) return s_.unplug_at_end ? -1 : 0;
      const auto& r = s_.reads[next_++];
      std::copy(r.begin(), r.begin() + static_cast<long>(std::min(size, r.size())), buffer);
      return static_cast<int>(r.size());
    }

   private:
    Script s_;
    std::size_t next_ = 0;
  };
};

TEST(SpaceMouseSource, OpensOnlyTheMultiAxisInterfaceAndReenumeratesAfterUnplug) {
  auto backend = std::make_unique<FakeBackend>();
  FakeBackend* fake = backend.get();
  // The receiver's keyboard interface (usage page 1 / usage 6) must not be opened.
  fake->devices = {{"/dev/hidraw0", 0x256f, 0xc652, 1, 6, "keyboard"},
                   {"/dev/hidraw1", 0x256f, 0xc652, 1, 8, "SpaceMouse Wireless"},
                   {"/dev/hidraw2", 0x046d, 0xc52b, 1, 8, "Unifying receiver"}};
  const auto push = report(1, {350, 0, 0, 0, 0, 0});
  // Deflected for 10 polls (one report each), then the cable is pulled.
  FakeBackend::Script s;
  for (int i = 0; i < 10; ++i) {
    s.reads.push_back(push);
    s.reads.push_back({});  // nothing more waiting in this poll
  }
  fake->scripts.push_back(s);
  FakeBackend::Script replug;
  replug.unplug_at_end = false;
  fake->scripts.push_back(replug);
  SpaceMouseSource source(std::move(backend));
  Pose p = source.poll(0.0);
  EXPECT_TRUE(source.connected());
  EXPECT_EQ(source.device_name(), "SpaceMouse Wireless");
  for (int i = 1; i < 10; ++i) p = source.poll(0.01 * i);  // the other nine reports
  EXPECT_GT(p.translation.x, 0.0);
  EXPECT_EQ(p.status, PoseStatus::Valid);
  const double x = p.translation.x;
  const std::size_t before = source.enumerations();
  p = source.poll(0.10);  // the read fails: unplugged mid-motion
  EXPECT_FALSE(source.connected());
  EXPECT_EQ(p.status, PoseStatus::Lost);
  EXPECT_EQ(p.translation.x, x);  // velocity zero at once: no motion after the pull
  p = source.poll(0.2);           // it looks again and finds the device plugged back in
  EXPECT_GT(source.enumerations(), before);
  EXPECT_TRUE(source.connected());
  EXPECT_EQ(p.translation.x, x);  // it carries on from where the prop was
  EXPECT_EQ(p.status, PoseStatus::Valid);
  EXPECT_EQ(fake->opened, 2u);
}

TEST(SpaceMouseSource, LeftButtonStepsToTheNextProp) {
  auto backend = std::make_unique<FakeBackend>();
  backend->devices = {{"/dev/hidraw1", 0x046d, 0xc626, 1, 8, "SpaceNavigator"}};
  FakeBackend::Script s;
  s.unplug_at_end = false;
  s.reads = {{3, 0x01, 0x00}, {}, {3, 0x00, 0x00}, {}, {3, 0x01, 0x00}, {}};
  backend->scripts.push_back(s);
  SpaceMouseSource source(std::move(backend));
  EXPECT_EQ(source.prop(), "head");
  source.poll(0.0);
  EXPECT_EQ(source.prop(), "plane");
  source.poll(0.01);  // released
  EXPECT_EQ(source.prop(), "plane");
  source.poll(0.02);
  EXPECT_EQ(source.prop(), "wand");
}

}  // namespace
}  // namespace bsr::tracking
