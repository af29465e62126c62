// ArUco without a camera: markers drawn by OpenCV, warped into a known camera by a known pose,
// noise added, then tracked; and every input a camera or a config can get wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "bsr/error.hpp"
#include "bsr_tracking/aruco_source.hpp"
#include "bsr_tracking/aruco_tracker.hpp"
#include "bsr_tracking/camera_intrinsics.hpp"
#include "support/synthetic_camera.hpp"

namespace bsr::tracking {
namespace {

using namespace bsr::test;  // NOLINT: the synthetic camera

double angle_deg(const glm::dquat& a, const glm::dquat& b) {
  return glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))));
}

struct Truth {
  glm::dmat3 r;
  glm::dvec3 t;
};

// Seeded poses of a prop held half a metre from the camera: tilted 15-50 degrees about a
// random axis in the marker's plane, spun freely in it, up to 80 mm off the optical axis.
Truth random_pose(std::mt19937& rng, double distance = 500.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double spin = 2.0 * M_PI * u(rng);
  const double tilt = glm::radians(15.0 + 35.0 * u(rng));
  const double axis_angle = 2.0 * M_PI * u(rng);
  const glm::dvec3 axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  // Facing the camera first: the marker's z toward the camera (-z of the camera), y up
  // (-y of the camera).
  const glm::dmat3 facing(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1));
  const glm::dmat3 r = facing * glm::dmat3(glm::mat3_cast(glm::angleAxis(tilt, axis))) *
                       glm::dmat3(glm::mat3_cast(glm::angleAxis(spin, glm::dvec3(0, 0, 1))));
  const glm::dvec3 t(160.0 * (u(rng) - 0.5), 120.0 * (u(rng) - 0.5), distance);
  return {r, t};
}

ArucoConfig one_marker(double length = 80.0) {
  ArucoConfig c;
  c.targets.push_back({"plane", 7, 1, 1, length, 0.0});
  return c;
}

TEST(Aruco, SyntheticMarkerPoseWithin2mmAnd1DegreeOn95PercentAndNoFlipAccepted) {
  std::mt19937 rng(11);
  cv::RNG noise(11);
  const Printed marker = print_marker(7, 80.0);
  int good = 0, flipped = 0, used = 0;
  const int frames = 200;
  std::vector<double> t_err, r_err;
  for (int i = 0; i < frames; ++i) {
    ArucoTracker tracker(one_marker(), camera());  // a fresh tracker: no history settles a flip
    const Truth truth = random_pose(rng);
    const cv::Mat frame = photograph(marker, truth.r, truth.t, 3.0, noise);
    const auto records = tracker.track(frame, 0.0);
    ASSERT_EQ(records.size(), 1u);
    const Pose& p = records[0].pose;
    if (!p.usable()) continue;
    ++used;
    const double te = glm::length(p.translation - truth.t);
    const double re = angle_deg(p.rotation, glm::quat_cast(truth.r));
    t_err.push_back(te);
    r_err.push_back(re);
    if (te < 2.0 && re < 1.0) ++good;
    if (re > 5.0) ++flipped;  // the flip is off by about twice the tilt, 30 degrees or more
  }
  std::sort(t_err.begin(), t_err.end());
  std::sort(r_err.begin(), r_err.end());
  RecordProperty("used", used);
  std::printf(
      "ArUco synthetic: %d/%d within 2 mm and 1 deg, %d used, %d flipped; "
      "median %.3f mm %.3f deg, 95th %.3f mm %.3f deg\n",
      good, frames, used, flipped, t_err[t_err.size() / 2], r_err[r_err.size() / 2],
      t_err[t_err.size() * 95 / 100], r_err[r_err.size() * 95 / 100]);
  EXPECT_GE(good, frames * 95 / 100);
  EXPECT_EQ(flipped, 0);
}

TEST(Aruco, SyntheticGridBoardPose) {
  std::mt19937 rng(5);
  cv::RNG noise(5);
  const Printed board = print_board(2, 2, 36.0, 8.0, 20);
  ArucoConfig config;
  config.targets.push_back({"head", 20, 2, 2, 36.0, 8.0});
  int good = 0, flipped = 0;
  const int frames = 60;
  for (int i = 0; i < frames; ++i) {
    ArucoTracker tracker(config, camera());
    Truth truth = random_pose(rng);
    // The board's y and z run opposite a single marker's.
    truth.r = truth.r * glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1));
    truth.t -= truth.r * glm::dvec3(40.0, 40.0, 0.0);  // the board's centre where a marker's is
    const auto records = tracker.track(photograph(board, truth.r, truth.t, 3.0, noise), 0.0);
    const Pose& p = records.at(0).pose;
    if (!p.usable()) continue;
    const double te = glm::length(p.translation - truth.t);
    const double re = angle_deg(p.rotation, glm::quat_cast(truth.r));
    if (te < 2.0 && re < 1.0) ++good;
    if (re > 5.0) ++flipped;
  }
  EXPECT_GE(good, frames * 95 / 100);
  EXPECT_EQ(flipped, 0);
}

TEST(Aruco, AFrontalMarkerIsSettledByThePropsRecentPoseOrNotUsed) {
  // Seen straight on, the two IPPE poses explain the corners almost equally: the flip.
  std::mt19937 rng(2);
  cv::RNG noise(2);
  const Printed marker = print_marker(7, 80.0);
  const glm::dmat3 facing(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1));
  const glm::dmat3 r =
      facing * glm::dmat3(glm::mat3_cast(glm::angleAxis(glm::radians(3.0), glm::dvec3(1, 0, 0))));
  const glm::dvec3 t(0.0, 0.0, 500.0);
  const cv::Mat frame = photograph(marker, r, t, 3.0, noise);
  ArucoTracker fresh(one_marker(), camera());
  const Pose first = fresh.track(frame, 0.0).at(0).pose;
  if (first.usable()) {
    // Taken without history only when the other pose fits clearly worse.
    EXPECT_LT(angle_deg(first.rotation, glm::quat_cast(r)), 5.0);
  } else {
    EXPECT_EQ(first.status, PoseStatus::Lost);
    EXPECT_NE(fresh.last_reasons().at("plane").find("flip"), std::string::npos);
  }
  // With the prop's pose a moment ago, the nearer of the two is taken.
  ArucoTracker tracked(one_marker(), camera());
  const glm::dmat3 r_before =
      facing * glm::dmat3(glm::mat3_cast(glm::angleAxis(glm::radians(25.0), glm::dvec3(1, 0, 0))));
  ASSERT_TRUE(tracked.track(photograph(marker, r_before, t, 3.0, noise), 0.0).at(0).pose.usable());
  const Pose settled = tracked.track(frame, 0.1).at(0).pose;
  ASSERT_TRUE(settled.usable());
  EXPECT_LT(angle_deg(settled.rotation, glm::quat_cast(r)), 2.0);
}

TEST(Aruco, RefusesWhatIsNotAFrameACornerOrACamera) {
  ArucoTracker tracker(one_marker(), camera());
  // NaN corners.
  std::string why;
  const std::array<glm::dvec2, 4> nan_corners{glm::dvec2(300, 200), glm::dvec2(NAN, 200),
                                              glm::dvec2(340, 240), glm::dvec2(300, 240)};
  EXPECT_EQ(tracker.pose_from_corners("plane", nan_corners, 0.0, &why).status, PoseStatus::Refused);
  EXPECT_NE(why.find("not finite"), std::string::npos);
  // Empty and non-image frames.
  EXPECT_EQ(tracker.track(cv::Mat(), 0.0).at(0).pose.status, PoseStatus::Refused);
  EXPECT_EQ(tracker.track(cv::Mat(10, 10, CV_32F, cv::Scalar(0)), 0.0).at(0).pose.status,
            PoseStatus::Refused);
  // A frame without the marker: lost, not refused.
  EXPECT_EQ(tracker.track(cv::Mat(kHeight, kWidth, CV_8U, cv::Scalar(128)), 0.0).at(0).pose.status,
            PoseStatus::Lost);
  // Zero intrinsics, a marker length of zero, an id the dictionary lacks, a shared marker.
  CameraIntrinsics zero;
  EXPECT_THROW(ArucoTracker(one_marker(), zero), Error);
  EXPECT_THROW(ArucoTracker(one_marker(0.0), camera()), Error);
  ArucoConfig bad_id = one_marker();
  bad_id.targets[0].first_id = 50;
  EXPECT_THROW(ArucoTracker(bad_id, camera()), Error);
  ArucoConfig shared = one_marker();
  shared.targets.push_back({"wand", 7, 1, 1, 40.0, 0.0});
  EXPECT_THROW(ArucoTracker(shared, camera()), Error);
  ArucoConfig bad_dictionary = one_marker();
  bad_dictionary.dictionary = "DICT_9X9_1";
  EXPECT_THROW(ArucoTracker(bad_dictionary, camera()), Error);
  try {
    ArucoTracker(one_marker(0.0), camera());
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("marker length"), std::string::npos);
  }
}

TEST(Aruco, IntrinsicsFileIsReadAndBadOnesRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "bsr_aruco_intrinsics";
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "camera.yml").string();
  {
    cv::FileStorage fs(good, cv::FileStorage::WRITE);
    fs << "image_width" << kWidth << "image_height" << kHeight;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 800, 0, 319.5, 0, 810, 239.5, 0, 0, 1);
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  const CameraIntrinsics c = read_camera_intrinsics(good);
  EXPECT_EQ(c.fx, 800.0);
  EXPECT_EQ(c.fy, 810.0);
  EXPECT_EQ(c.cy, 239.5);
  EXPECT_EQ(c.distortion.size(), 5u);
  EXPECT_EQ(c.width, kWidth);
  const std::string zero = (dir / "zero.yml").string();
  {
    cv::FileStorage fs(zero, cv::FileStorage::WRITE);
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 0, 0, 0, 0, 0, 0, 0, 0, 1);
  }
  EXPECT_THROW(read_camera_intrinsics(zero), Error);
  const std::string none = (dir / "none.yml").string();
  {
    cv::FileStorage fs(none, cv::FileStorage::WRITE);
    fs << "something" << 1;
  }
  try {
    read_camera_intrinsics(none);
    ADD_FAILURE() << "a file without camera_matrix was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(none), std::string::npos);
  }
  EXPECT_THROW(read_camera_intrinsics((dir / "missing.yml").string()), Error);
}

TEST(Aruco, VideoEndHoldsTheLastPoseMarkedStale) {
  const auto dir = std::filesystem::temp_directory_path() / "bsr_aruco_video";
  std::filesystem::create_directories(dir);
  const std::string video = (dir / "props.avi").string();
  const std::string intrinsics = (dir / "camera.yml").string();
  {
    cv::FileStorage fs(intrinsics, cv::FileStorage::WRITE);
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 800, 0, 319.5, 0, 800, 239.5, 0, 0, 1);
  }
  std::mt19937 rng(4);
  cv::RNG noise(4);
  const Printed marker = print_marker(7, 80.0);
  const Truth truth = random_pose(rng);
  {
    // OpenCV's own MJPEG writer, so the test needs no codec library.
    cv::VideoWriter writer(video, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           25.0, cv::Size(kWidth, kHeight), true);
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 5; ++i) {
      cv::Mat colour;
      cv::cvtColor(photograph(marker, truth.r, truth.t, 1.0, noise), colour, cv::COLOR_GRAY2BGR);
      writer.write(colour);
    }
  }
  ArucoSourceConfig config;
  config.video = video;
  config.intrinsics = intrinsics;
  config.aruco = one_marker();
  ArucoSource source(config);
  EXPECT_NEAR(source.frame_interval_s(), 0.04, 1e-6);
  Pose last;
  for (int i = 0; i < 5; ++i) {
    const auto r = source.next(0.04 * i);
    ASSERT_EQ(r.size(), 1u);
    if (r[0].pose.usable()) last = r[0].pose;
  }
  ASSERT_TRUE(last.usable());
  EXPECT_LT(glm::length(last.translation - truth.t), 3.0);
  const auto after = source.next(1.0);
  EXPECT_TRUE(source.ended());
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].pose.status, PoseStatus::Stale);
  EXPECT_EQ(after[0].pose.translation, last.translation);  // held, not moved
  // A file that is not there is refused by name.
  config.video = (dir / "missing.avi").string();
  try {
    ArucoSource missing(config);
    ADD_FAILURE() << "a missing video was opened";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.avi"), std::string::npos);
  }
  // A FIFO named as the video is refused at once: OpenCV would wait for a writer forever.
  const std::string fifo = (dir / "fifo.avi").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  config.video = fifo;
  try {
    ArucoSource never(config);
    ADD_FAILURE() << "a FIFO was opened as a video";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fifo + ": is a FIFO"), std::string::npos) << e.what();
  }
  std::filesystem::remove(fifo);
}

}  // namespace
}  // namespace bsr::tracking
