// The tracker bridge drives the viewer: a plane pose moves the plane widget (BSR only
// recomposites), a wand pose moves the wand (BSR does nothing), a head pose turns the volume
// (BSR re-projects: a new view); a refused pose moves nothing; a replayed log drives all three.
#include <vtkCamera.h>
#include <vtkPlaneWidget.h>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest/QtTest>

#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "bsr_phantom/phantom.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "gui/main_window.hpp"
#include "gui/tracking_panel.hpp"
#include "support/synthetic_camera.hpp"

namespace bsr::gui {

class TrackingBindingsTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<MainWindow> window_;

  static std::uint64_t runs(const Stats& s, Stage stage) { return s[stage].runs; }

  tracking::Pose pose(const glm::dvec3& t, const glm::dquat& q, double time) {
    return tracking::pose_from_parts(t, q, time);
  }

 private slots:
  void initTestCase() {
    const std::int64_t dims[3] = {90, 110, 100};
    phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(2.0));
    SceneInput input;
    input.volume = scene.volume;
    input.substances = scene.substances;
    window_ = std::make_unique<MainWindow>(std::move(input));
    window_->resize(1000, 600);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    // At least the window's minimum once shown: Qt would grow it later, mid-test, and a
    // resized view is a new view.
    window_->resize(std::max(1000, window_->minimumSizeHint().width()), 600);
    QTest::qWait(50);
    window_->render_all();
  }

  void planePoseOnlyRecomposites() {
    const Stats s0 = window_->bsr_stats();
    window_->tracker().publish("plane", pose({0, 7, 0}, glm::dquat(1, 0, 0, 0), 1.0));
    window_->apply_tracking();
    double o[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
    QCOMPARE(o[1], window_->bsr_renderer().volume().center_world().y + 7.0);
    const Stats& s1 = window_->bsr_stats();
    QCOMPARE(runs(s1, Stage::Projection), runs(s0, Stage::Projection));
    QVERIFY(runs(s1, Stage::Compositing) > runs(s0, Stage::Compositing));
  }

  void wandPoseCostsBsrNothing() {
    const Stats s0 = window_->bsr_stats();
    window_->tracker().publish("wand", pose({40, -80, 30}, glm::dquat(1, 0, 0, 0), 2.0));
    window_->apply_tracking();
    const Stats& s1 = window_->bsr_stats();
    for (std::size_t st = 0; st < kStageCount; ++st)
      QCOMPARE(s1.stages[st].runs, s0.stages[st].runs);
  }

  void headPoseIsANewView() {
    const Stats s0 = window_->bsr_stats();
    double before[3];
    window_->camera()->GetDirectionOfProjection(before);
    window_->tracker().publish(
        "head", pose({0, 0, 0}, glm::angleAxis(glm::radians(20.0), glm::dvec3(0, 0, 1)), 3.0));
    window_->apply_tracking();
    window_->render_all();
    double after[3];
    window_->camera()->GetDirectionOfProjection(after);
    // The head turning by R about z is the camera's direction of projection turned by R^T.
    const glm::dmat3 rt =
        glm::transpose(glm::mat3_cast(glm::angleAxis(glm::radians(20.0), glm::dvec3(0, 0, 1))));
    const glm::dvec3 expected = rt * glm::dvec3(before[0], before[1], before[2]);
    QVERIFY(glm::length(expected - glm::dvec3(after[0], after[1], after[2])) < 1e-9);
    QVERIFY(runs(window_->bsr_stats(), Stage::Projection) > runs(s0, Stage::Projection));
  }

  void refusedPoseMovesNothing() {
    double o0[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o0);
    const std::size_t refused = window_->tracker().refused_count();
    window_->tracker().publish("plane", pose({std::nan(""), 0, 0}, glm::dquat(1, 0, 0, 0), 4.0));
    window_->apply_tracking();
    double o1[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o1);
    QCOMPARE(window_->tracker().refused_count(), refused + 1);
    QCOMPARE(o1[1], o0[1]);
  }

  void replayedLogDrivesTheProps() {
    // Plate and wand first: BSR recomposites for the plate and never projects.
    tracking::PoseLog log;
    for (int i = 0; i <= 10; ++i) {
      const double t = 0.02 * i;
      log.records.push_back({"plane", pose({0, -1.0 * i, 0}, glm::dquat(1, 0, 0, 0), t)});
      log.records.push_back({"wand", pose({10.0 * i, 0, 0}, glm::dquat(1, 0, 0, 0), t)});
    }
    QTest::qWait(50);  // what earlier tests scheduled has rendered
    window_->render_all();
    const Stats s0 = window_->bsr_stats();
    window_->start_replay(log);
    QTRY_VERIFY_WITH_TIMEOUT(window_->replay_finished(), 5000);
    QTest::qWait(50);  // the tick that took the last records has applied them
    window_->render_all();
    double o[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
    QCOMPARE(o[1], window_->bsr_renderer().volume().center_world().y - 10.0);
    const Stats s1 = window_->bsr_stats();  // a copy: the window's own keeps counting
    QCOMPARE(runs(s1, Stage::Projection), runs(s0, Stage::Projection));
    QVERIFY(runs(s1, Stage::Compositing) > runs(s0, Stage::Compositing));
    // Then the head: every head move is a new view.
    tracking::PoseLog head;
    for (int i = 0; i <= 5; ++i) {
      head.records.push_back(
          {"head",
           pose({0, 0, 0}, glm::angleAxis(glm::radians(4.0 * i), glm::dvec3(0, 0, 1)), 0.03 * i)});
    }
    window_->start_replay(head);
    QTRY_VERIFY_WITH_TIMEOUT(window_->replay_finished(), 5000);
    QTest::qWait(50);
    window_->render_all();
    QVERIFY(runs(window_->bsr_stats(), Stage::Projection) > runs(s1, Stage::Projection));
  }

  void calibrationStepMakesTheHeldPoseTheReference() {
    const glm::dvec3 c = window_->bsr_renderer().volume().center_world();
    // A plate tracked somewhere a camera would see it: half a metre off, turned.
    const tracking::Pose held =
        pose({20, 500, -30}, glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 0))), 10.0);
    window_->tracker().publish("plane", held);
    window_->apply_tracking();
    double o[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
    QVERIFY(std::abs(o[1] - c.y) > 100.0);  // uncalibrated: far from the volume
    // The user holds the plate in its reference pose and presses Calibrate.
    auto* button = window_->tracking_panel()->findChild<QPushButton*>("calibrate_plane");
    QVERIFY(button);
    QTest::mouseClick(button, Qt::LeftButton);
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
    const double h = window_->bsr_renderer().volume().bounding_radius_mm();
    QVERIFY(std::abs(o[0] - (c.x - h)) < 1e-6);  // the reference: coronal through the centre
    QVERIFY(std::abs(o[1] - c.y) < 1e-6);
    QVERIFY(std::abs(o[2] - (c.z - h)) < 1e-6);
    // Stored in the session and restored from it.
    app::Session session = window_->session();
    QCOMPARE(session.calibrations.count("plane"), std::size_t{1});
    auto* clear = window_->tracking_panel()->findChild<QPushButton*>("clear_plane");
    QTest::mouseClick(clear, Qt::LeftButton);
    QCOMPARE(window_->tracker().calibrations().count("plane"), std::size_t{0});
    window_->apply_session(session);
    QCOMPARE(window_->tracker().calibrations().count("plane"), std::size_t{1});
    window_->tracker().clear_calibration("plane");
    // A prop with no pose cannot be calibrated, and says so.
    QVERIFY(!window_->calibrate_prop("nothing"));
  }

  void stalePropIsMarkedInThePanel() {
    window_->tracker().set_stale_after(0.05);
    window_->tracker().publish("wand", pose({5, 5, 5}, glm::dquat(1, 0, 0, 0), 20.0), "test");
    window_->apply_tracking();
    QTest::qWait(100);
    window_->apply_tracking();
    window_->tracking_panel()->refresh();
    QTableWidget* t = window_->tracking_panel()->table();
    int row = -1;
    for (int r = 0; r < t->rowCount(); ++r) {
      if (t->item(r, 0)->text() == "wand") row = r;
    }
    QVERIFY(row >= 0);
    QVERIFY2(t->item(row, 2)->text().startsWith("stale"), qPrintable(t->item(row, 2)->text()));
    window_->tracker().set_stale_after(0.5);
  }

  void arucoVideoDrivesThePlate() {
    // A video of a marker on the plate, a known pose, through the same path a camera takes.
    const auto dir = std::filesystem::temp_directory_path() / "bsr_gui_aruco";
    std::filesystem::create_directories(dir);
    const std::string video = (dir / "plate.avi").string();
    {
      cv::FileStorage fs((dir / "camera.yml").string(), cv::FileStorage::WRITE);
      fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 800, 0, 319.5, 0, 800, 239.5, 0, 0, 1);
    }
    const glm::dmat3 r(glm::dvec3(1, 0, 0), glm::dvec3(0, -std::cos(0.5), -std::sin(0.5)),
                       glm::dvec3(0, std::sin(0.5), -std::cos(0.5)));
    const glm::dvec3 t(10.0, -20.0, 480.0);
    {
      const test::Printed marker = test::print_marker(3, 80.0);
      cv::RNG noise(1);
      cv::VideoWriter writer(video, cv::CAP_OPENCV_MJPEG,
                             cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                             cv::Size(test::kWidth, test::kHeight), true);
      QVERIFY(writer.isOpened());
      for (int i = 0; i < 8; ++i) {
        cv::Mat colour;
        cv::cvtColor(test::photograph(marker, r, t, 1.0, noise), colour, cv::COLOR_GRAY2BGR);
        writer.write(colour);
      }
    }
    const std::string config = (dir / "aruco.json").string();
    std::ofstream(config) << R"({"video": "plate.avi", "intrinsics": "camera.yml",
                                  "props": [{"prop": "plane", "id": 3, "length_mm": 80}]})";
    window_->start_aruco(config);
    // Uncalibrated, the plate's rectangle is the marker's pose applied about the centre.
    const glm::dvec3 c = window_->bsr_renderer().volume().center_world();
    const double h = window_->bsr_renderer().volume().bounding_radius_mm();
    const glm::dvec3 expected = c + r * glm::dvec3(-h, 0.0, -h) + t;
    auto error = [&] {
      double o[3];
      window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
      return glm::length(glm::dvec3(o[0], o[1], o[2]) - expected);
    };
    // The marker's pose error (a few mm at most, 95th percentile near 1 mm) swung out to the
    // rectangle's corner h away, so the bound is on angle times h plus the offset. Waited
    // for, not sampled once: on a busy machine the video's frames come as the thread can
    // decode them (the plate was stale before the video, from earlier tests' poses, so a
    // stale status alone says nothing).
    const double bound = 3.0 + h * glm::radians(0.5);
    QTRY_VERIFY_WITH_TIMEOUT(error() < bound, 10000);
    QVERIFY2(error() < bound, qPrintable(QString::number(error())));
  }

  void cleanupTestCase() { window_.reset(); }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::TrackingBindingsTest)
#include "tracking_bindings_test.moc"
