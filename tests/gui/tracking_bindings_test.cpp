// The tracker bridge drives the viewer: a plane pose moves the plane widget (BSR only
// recomposites), a wand pose moves the wand (BSR does nothing), a head pose turns the volume
// (BSR re-projects: a new view); a refused pose moves nothing; a replayed log drives all three.
#include <vtkCamera.h>
#include <vtkPlaneWidget.h>
#include <QtTest/QtTest>

#include <memory>

#include "bsr/phantom.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "gui/main_window.hpp"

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
    tracking::PoseLog log;
    for (int i = 0; i <= 10; ++i) {
      const double t = 0.02 * i;
      log.records.push_back({"plane", pose({0, -1.0 * i, 0}, glm::dquat(1, 0, 0, 0), t)});
      log.records.push_back({"wand", pose({10.0 * i, 0, 0}, glm::dquat(1, 0, 0, 0), t)});
    }
    window_->start_replay(log);
    QTRY_VERIFY_WITH_TIMEOUT(window_->replay_finished(), 5000);
    QTest::qWait(50);  // the tick that took the last records has applied them
    double o[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o);
    QCOMPARE(o[1], window_->bsr_renderer().volume().center_world().y - 10.0);
  }

  void cleanupTestCase() { window_.reset(); }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::TrackingBindingsTest)
#include "tracking_bindings_test.moc"
