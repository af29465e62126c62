// Qt Test drives the viewer's window on the phantom, as a user would through its widgets:
// moving the plane widget recomposites only (no projection), and only inside the polygon's
// projection; an opacity edit in the substances table recomposites only; several selected
// rows take one edit; a bad value is refused and leaves the substance as it was.
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkPlaneWidget.h>
#include <vtkTransform.h>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QtTest/QtTest>

#include <cmath>
#include <cstring>
#include <memory>
#include <set>

#include "bsr/error.hpp"
#include "bsr/phantom.hpp"
#include "gui/main_window.hpp"
#include "gui/substance_table.hpp"
#include "session.hpp"

namespace bsr::gui {

class MainWindowTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<MainWindow> window_;
  glm::dvec3 centre_{0.0};
  double radius_ = 0.0;

  SubstanceTable* table() { return window_->findChild<SubstanceTable*>(); }

  static std::uint64_t runs(const Stats& s, Stage stage) { return s[stage].runs; }

 private slots:
  void initTestCase() {
    const std::int64_t dims[3] = {90, 110, 100};
    phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(2.0));
    SceneInput input;
    input.volume = scene.volume;
    input.substances = scene.substances;
    input.title = "phantom";
    centre_ = scene.volume->center_world();
    radius_ = scene.volume->bounding_radius_mm();
    window_ = std::make_unique<MainWindow>(std::move(input));
    window_->resize(1200, 700);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    window_->render_all();
    QVERIFY(window_->bsr_frame().width > 0);
  }

  void planeMoveOnlyRecompositesInsideThePolygon() {
    window_->render_all();
    const Frame before = window_->bsr_frame();
    const Stats s0 = window_->bsr_stats();
    // A smaller polygon than the default, through the centre, 2 mm further back.
    const double h = 0.4 * radius_;
    const glm::dvec3 o = centre_ + glm::dvec3(-h, 2.0, -h);
    const glm::dvec3 p1 = centre_ + glm::dvec3(h, 2.0, -h);
    const glm::dvec3 p2 = centre_ + glm::dvec3(-h, 2.0, h);
    window_->set_plane(o, p1, p2);
    window_->render_all();
    const Frame after = window_->bsr_frame();
    const Stats& s1 = window_->bsr_stats();
    QCOMPARE(runs(s1, Stage::Projection), runs(s0, Stage::Projection));
    QCOMPARE(runs(s1, Stage::Splatting), runs(s0, Stage::Splatting));
    QCOMPARE(runs(s1, Stage::Shading), runs(s0, Stage::Shading));
    QCOMPARE(runs(s1, Stage::Surfaces), runs(s0, Stage::Surfaces));
    QVERIFY(runs(s1, Stage::Compositing) > runs(s0, Stage::Compositing));

    // The default polygon covers the whole head, so this first move may change any pixel of
    // it; the second move below, of the small polygon, is the one that bounds the change.
    const View& v = window_->bsr_renderer().view();
    auto project = [&](const glm::dvec3& x) {
      const glm::dvec3 r = v.rotation * (x - centre_);
      return glm::dvec2(r.x / v.pixel_mm + 0.5 * v.width + v.pan_px.x,
                        r.y / v.pixel_mm + 0.5 * v.height + v.pan_px.y);
    };
    // Pixels that differ, and those of them more than a pixel outside the box of `corners`.
    auto changes = [&](const Frame& a, const Frame& b, std::initializer_list<glm::dvec3> corners) {
      glm::dvec2 lo(1e30), hi(-1e30);
      for (const auto& c : corners) {
        lo = glm::min(lo, project(c));
        hi = glm::max(hi, project(c));
      }
      std::size_t changed = 0, outside = 0;
      for (int y = 0; y < b.height; ++y) {
        for (int x = 0; x < b.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * b.width + x;
          if (std::memcmp(&a.rgba[4 * i], &b.rgba[4 * i], 4) == 0) continue;
          ++changed;
          const glm::dvec2 c(x + 0.5, y + 0.5);
          if (c.x < lo.x - 1 || c.x > hi.x + 1 || c.y < lo.y - 1 || c.y > hi.y + 1) ++outside;
        }
      }
      return std::pair<std::size_t, std::size_t>(changed, outside);
    };
    QVERIFY(changes(before, after, {o}).first > 100);

    // Moving the small polygon again changes nothing outside its own projection.
    const Frame mid = after;
    const glm::dvec3 d(0, 3, 0);
    window_->set_plane(o + d, p1 + d, p2 + d);
    window_->render_all();
    const auto [changed, outside] =
        changes(mid, window_->bsr_frame(),
                {o, p1, p2, p1 + p2 - o, o + d, p1 + d, p2 + d, p1 + p2 - o + d});
    QVERIFY(changed > 10);
    QCOMPARE(outside, std::size_t{0});
    QCOMPARE(runs(window_->bsr_stats(), Stage::Projection), runs(s0, Stage::Projection));
  }

  void draggingTheWidgetInAVtkViewMovesEveryPlane() {
    window_->render_all();
    const Stats s0 = window_->bsr_stats();
    vtkPlaneWidget* w = window_->plane_widget(MainWindow::kSurface);
    // As the widget's own interaction does: new geometry, then InteractionEvent per step.
    for (int step = 1; step <= 3; ++step) {
      const glm::dvec3 o = centre_ + glm::dvec3(-radius_, 2.0 * step, -radius_);
      const glm::dvec3 p1 = centre_ + glm::dvec3(radius_, 2.0 * step, -radius_);
      const glm::dvec3 p2 = centre_ + glm::dvec3(-radius_, 2.0 * step, radius_);
      w->SetOrigin(o.x, o.y, o.z);
      w->SetPoint1(p1.x, p1.y, p1.z);
      w->SetPoint2(p2.x, p2.y, p2.z);
      w->InvokeEvent(vtkCommand::InteractionEvent);
    }
    w->InvokeEvent(vtkCommand::EndInteractionEvent);
    double o_bsr[3], o_ray[3];
    window_->plane_widget(MainWindow::kBsr)->GetOrigin(o_bsr);
    window_->plane_widget(MainWindow::kRaycast)->GetOrigin(o_ray);
    QCOMPARE(o_bsr[1], centre_.y + 6.0);
    QCOMPARE(o_ray[1], centre_.y + 6.0);
    const Stats& s1 = window_->bsr_stats();
    QCOMPARE(runs(s1, Stage::Projection), runs(s0, Stage::Projection));
    QVERIFY(runs(s1, Stage::Compositing) >= runs(s0, Stage::Compositing) + 3);
  }

  void opacityEditOnlyRecomposites() {
    window_->render_all();
    const Stats s0 = window_->bsr_stats();
    table()->edit(0, SubstanceTable::kOpacity, "0.5");
    QCOMPARE(table()->substances()[0].opacity, 0.5f);
    window_->render_all();
    const Stats& s1 = window_->bsr_stats();
    QCOMPARE(runs(s1, Stage::Surfaces), runs(s0, Stage::Surfaces));
    QCOMPARE(runs(s1, Stage::Projection), runs(s0, Stage::Projection));
    QCOMPARE(runs(s1, Stage::Splatting), runs(s0, Stage::Splatting));
    QCOMPARE(runs(s1, Stage::Shading), runs(s0, Stage::Shading));
    QVERIFY(runs(s1, Stage::Compositing) > runs(s0, Stage::Compositing));
    QCOMPARE(window_->bsr_renderer().substances()[0].opacity, 0.5f);
  }

  void oneEditAppliesToEverySelectedRow() {
    SubstanceTable* t = table();
    t->clearSelection();
    for (int row : {1, 2, 3}) t->item(row, SubstanceTable::kAmbient)->setSelected(true);
    t->edit(2, SubstanceTable::kAmbient, "0.3");
    for (int row : {1, 2, 3}) {
      QCOMPARE(window_->bsr_renderer().substances()[static_cast<std::size_t>(row)].ambient, 0.3f);
    }
    QVERIFY(window_->bsr_renderer().substances()[4].ambient != 0.3f);
    t->clearSelection();
  }

  void badValueRefusedAndKept() {
    SubstanceTable* t = table();
    QSignalSpy refused(t, &SubstanceTable::editRefused);
    const float before = window_->bsr_renderer().substances()[1].opacity;
    t->edit(1, SubstanceTable::kOpacity, "2.5");
    QCOMPARE(refused.count(), 1);
    QCOMPARE(window_->bsr_renderer().substances()[1].opacity, before);
    QCOMPARE(t->item(1, SubstanceTable::kOpacity)->text().toFloat(), before);
    t->edit(1, SubstanceTable::kCharacter, "bumpy");
    QCOMPARE(refused.count(), 2);
  }

  void hiddenViewDoesNoWork() {
    window_->set_view_visible(MainWindow::kBsr, false);
    const Stats s0 = window_->bsr_stats();
    window_->set_plane(centre_ + glm::dvec3(-10, 5, -10), centre_ + glm::dvec3(10, 5, -10),
                       centre_ + glm::dvec3(-10, 5, 10));
    window_->render_all();
    QCOMPARE(window_->bsr_stats().frames, s0.frames);
    window_->set_view_visible(MainWindow::kBsr, true);
    QVERIFY(window_->bsr_stats().frames > s0.frames);
  }

  void sessionRoundTripsEveryProperty() {
    Substance s = window_->bsr_renderer().substances()[2];
    s.colour = {0.1f, 0.2f, 0.3f};
    s.character = SurfaceCharacter::Smooth;
    s.visible = false;
    s.permeable = false;
    s.opacity = 0.25f;
    s.ambient = 0.05f;
    s.diffuse = 0.6f;
    s.specular = 0.4f;
    s.specular_exponent = 33.0f;
    s.center = 0.3f;
    s.window = 0.2f;
    window_->set_substance(2, s);
    window_->camera()->Azimuth(17.0);
    window_->camera()->Elevation(-8.0);
    window_->camera()->SetParallelScale(window_->camera()->GetParallelScale() * 0.8);
    window_->set_plane(centre_ + glm::dvec3(-30, 4, -30), centre_ + glm::dvec3(30, 4, -30),
                       centre_ + glm::dvec3(-30, 4, 30));
    window_->set_view_visible(MainWindow::kSurface, false);
    const app::Session saved = window_->session();
    const QString path = QDir::temp().filePath("bsr_gui_test_session.json");
    app::save_session(saved, path.toStdString());
    const app::Session loaded = app::load_session(path.toStdString());

    QCOMPARE(loaded.substances.size(), saved.substances.size());
    for (std::size_t i = 0; i < saved.substances.size(); ++i) {
      const Substance& a = saved.substances[i];
      const Substance& b = loaded.substances[i];
      QCOMPARE(b.name, a.name);
      QCOMPARE(b.label, a.label);
      QVERIFY(glm::all(glm::equal(b.colour, a.colour)));
      QVERIFY(b.character == a.character);
      QCOMPARE(b.visible, a.visible);
      QCOMPARE(b.permeable, a.permeable);
      QCOMPARE(b.opacity, a.opacity);
      QCOMPARE(b.ambient, a.ambient);
      QCOMPARE(b.diffuse, a.diffuse);
      QCOMPARE(b.specular, a.specular);
      QCOMPARE(b.specular_exponent, a.specular_exponent);
      QCOMPARE(b.center, a.center);
      QCOMPARE(b.window, a.window);
    }
    QVERIFY(loaded.camera_position == saved.camera_position);
    QVERIFY(loaded.camera_focal_point == saved.camera_focal_point);
    QVERIFY(loaded.camera_view_up == saved.camera_view_up);
    QCOMPARE(loaded.camera_parallel_scale, saved.camera_parallel_scale);
    QVERIFY(loaded.plane_origin == saved.plane_origin);
    QVERIFY(loaded.plane_point1 == saved.plane_point1);
    QVERIFY(loaded.plane_point2 == saved.plane_point2);
    QCOMPARE(loaded.clip_enabled, saved.clip_enabled);
    QVERIFY(loaded.views_visible == saved.views_visible);
    QCOMPARE(loaded.scene.phantom_dims, saved.scene.phantom_dims);

    // A second window on the same scene takes the session and gives the same one back.
    SceneInput input;
    const std::int64_t dims[3] = {90, 110, 100};
    phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(2.0));
    input.volume = scene.volume;
    input.substances = scene.substances;
    MainWindow other(std::move(input));
    other.show();
    QVERIFY(QTest::qWaitForWindowExposed(&other));
    other.apply_session(loaded);
    const app::Session again = other.session();
    QCOMPARE(again.substances[2].opacity, 0.25f);
    QVERIFY(again.substances[2].character == SurfaceCharacter::Smooth);
    QVERIFY(again.camera_position == saved.camera_position);
    QVERIFY(again.plane_point2 == saved.plane_point2);
    QVERIFY(again.views_visible == saved.views_visible);
    QVERIFY(!other.view_visible(MainWindow::kSurface));
    window_->set_view_visible(MainWindow::kSurface, true);
    QFile::remove(path);
  }

  void truncatedSessionRefused() {
    const QString path = QDir::temp().filePath("bsr_gui_test_truncated.json");
    app::save_session(window_->session(), path.toStdString());
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadWrite));
    const qint64 size = f.size();
    QVERIFY(f.resize(size / 2));
    f.close();
    try {
      app::load_session(path.toStdString());
      QFAIL("a session cut in half was loaded");
    } catch (const Error& e) {
      const QString msg = e.what();
      QVERIFY2(msg.contains(path) && msg.contains("truncated"), e.what());
    }
    QFile::remove(path);
  }

  void pointingAtAPixelNamesWhatIsThere() {
    window_->render_all();
    const Frame& f = window_->bsr_frame();
    // The frame's centre shows a substance; its description names it and its voxel.
    const int x = f.width / 2, y = f.height / 2;
    const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
    QVERIFY(f.substance[i] >= 0);
    const QString text = window_->describe_pixel(x, y);
    const Substance& s =
        window_->bsr_renderer().substances()[static_cast<std::size_t>(f.substance[i])];
    QVERIFY2(text.startsWith(QString::fromStdString(s.name)), qPrintable(text));
    QVERIFY2(text.contains("voxel") && text.contains("mm (LPS)") && text.contains("intensity"),
             qPrintable(text));
    // The voxel named is the one BSR's voxel-index buffer holds.
    const Volume& v = window_->bsr_renderer().volume();
    const std::int64_t vox = f.voxel[i];
    QVERIFY(text.contains(QString("voxel %1 %2 %3")
                              .arg(vox % v.dims[0])
                              .arg((vox / v.dims[0]) % v.dims[1])
                              .arg(vox / (v.dims[0] * v.dims[1]))));
    QVERIFY(window_->describe_pixel(0, 0).isEmpty());  // the corner is background
  }

  void slicePanelShowsTheCutWithOutlines() {
    window_->set_plane(centre_ + glm::dvec3(-radius_, 0, -radius_),
                       centre_ + glm::dvec3(radius_, 0, -radius_),
                       centre_ + glm::dvec3(-radius_, 0, radius_));
    const Frame& s = window_->slice();
    QVERIFY(s.width > 50 && s.height > 50);
    std::set<std::int32_t> seen(s.substance.begin(), s.substance.end());
    seen.erase(Frame::kNoSubstance);
    QVERIFY2(seen.size() >= 4, "a coronal cut through the head crosses skin, skull, csf, brain");
    // Outline pixels carry their substance's colour exactly.
    std::size_t outlined = 0;
    for (std::size_t i = 0; i < s.pixel_count(); ++i) {
      if (s.substance[i] < 0) continue;
      const glm::vec3 c =
          window_->bsr_renderer().substances()[static_cast<std::size_t>(s.substance[i])].colour;
      outlined += std::abs(s.rgba[4 * i] - std::lround(255.0f * c.r)) <= 1 &&
                          std::abs(s.rgba[4 * i + 1] - std::lround(255.0f * c.g)) <= 1 &&
                          std::abs(s.rgba[4 * i + 2] - std::lround(255.0f * c.b)) <= 1
                      ? 1
                      : 0;
    }
    QVERIFY(outlined > 100);
  }

  void vtkViewOptionsRebuildOffTheGuiThread() {
    vtk::VtkViewOptions o = window_->vtk_options(MainWindow::kRaycast);
    o.method = vtk::VtkMethod::RaycastGpu;
    o.sample_distance_voxels = 1.0;
    window_->set_vtk_options(MainWindow::kRaycast, o);
    vtk::VtkViewOptions so = window_->vtk_options(MainWindow::kSurface);
    so.smoothing_iterations = 10;
    so.marching_cubes = true;
    window_->set_vtk_options(MainWindow::kSurface, so);
    // The window keeps its old views until the new ones land.
    QVERIFY(window_->vtk_options(MainWindow::kRaycast).method == vtk::VtkMethod::RaycastCpu);
    window_->wait_for_views();
    QVERIFY(window_->vtk_options(MainWindow::kRaycast).method == vtk::VtkMethod::RaycastGpu);
    QCOMPARE(window_->vtk_options(MainWindow::kRaycast).sample_distance_voxels, 1.0);
    QCOMPARE(window_->vtk_options(MainWindow::kSurface).smoothing_iterations, 10);
    QVERIFY(window_->vtk_options(MainWindow::kSurface).marching_cubes);
    window_->render_all();
    // A blend over intensities works on this scene (it has them); a screenshot still saves.
    o.blend = vtk::Blend::MaximumIntensity;
    window_->set_vtk_options(MainWindow::kRaycast, o);
    window_->wait_for_views();
    QVERIFY(window_->vtk_options(MainWindow::kRaycast).blend == vtk::Blend::MaximumIntensity);
    const QString path = QDir::temp().filePath("bsr_gui_test_views.png");
    window_->save_screenshot(path.toStdString());
    QVERIFY(QFileInfo(path).size() > 1000);
    QFile::remove(path);
  }

  void movingTheWandCostsBsrNothing() {
    window_->render_all();
    const Stats s0 = window_->bsr_stats();
    auto t = vtkSmartPointer<vtkTransform>::New();
    t->Translate(centre_.x, centre_.y - radius_, centre_.z);
    window_->set_prop_transform(MainWindow::kWand, t);
    window_->set_prop_visible(MainWindow::kFrame, true);
    const Stats& s1 = window_->bsr_stats();
    for (std::size_t st = 0; st < kStageCount; ++st) {
      QCOMPARE(s1.stages[st].runs, s0.stages[st].runs);
    }
  }

  void cleanupTestCase() { window_.reset(); }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::MainWindowTest)
#include "main_window_test.moc"
