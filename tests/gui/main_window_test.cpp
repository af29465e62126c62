// Qt Test drives the viewer's window on the phantom, as a user would through its widgets:
// moving the plane widget recomposites only (no projection), and only inside the polygon's
// projection; an opacity edit in the substances table recomposites only; several selected
// rows take one edit; a bad value is refused and leaves the substance as it was. And the
// defects a new user met: messages and the pointer readout visible, a session with a farther
// camera opens with pictures, captions keep the last frame that did work, a drag on the plane
// turns the camera, a double click edits every selected row, keys that would desynchronise
// the views do nothing, closing asks about unsaved changes.
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPlaneWidget.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTransform.h>
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QMimeData>
#include <QMouseEvent>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTimer>
#include <QWheelEvent>
#include <QtTest/QtTest>

#include <algorithm>
#include <map>
#include <numeric>
#include <thread>

#include <cmath>
#include <cstring>
#include <memory>
#include <set>

#include <glm/gtc/epsilon.hpp>

#include "bsr/error.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "gui/main_window.hpp"
#include "gui/slice_panel.hpp"
#include "gui/substance_table.hpp"
#include "gui/view_pane.hpp"
#include "model/ortho_slices.hpp"
#include "session.hpp"
#include "support/dicom_series_writer.hpp"
#include "support/image_compare.hpp"
#include "vtkBSRPlaneWidget.h"

namespace bsr::gui {

class MainWindowTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<MainWindow> window_;
  glm::dvec3 centre_{0.0};
  std::vector<Substance> first_substances_;  // as the window opened
  double radius_ = 0.0;

  SubstanceTable* table() { return window_->findChild<SubstanceTable*>(); }

  static std::uint64_t runs(const Stats& s, Stage stage) { return s[stage].runs; }

  static SceneInput head_input() {
    const std::int64_t dims[3] = {90, 110, 100};
    phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(2.0));
    SceneInput input;
    input.volume = scene.volume;
    input.substances = scene.substances;
    input.title = "phantom";
    return input;
  }

  // A left-button drag through the view's interactor, as the mouse gives it (VTK's y is up).
  static void drag(vtkRenderWindowInteractor* i, int x, int y, int dx, int dy, bool shift) {
    i->SetEventInformation(x, y, 0, shift ? 1 : 0);
    i->InvokeEvent(vtkCommand::LeftButtonPressEvent);
    for (int k = 1; k <= 4; ++k) {
      i->SetEventInformation(x + dx * k / 4, y + dy * k / 4, 0, shift ? 1 : 0);
      i->InvokeEvent(vtkCommand::MouseMoveEvent);
    }
    i->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
  }

  static void key(vtkRenderWindowInteractor* i, char code) {
    int* size = i->GetRenderWindow()->GetSize();
    i->SetEventInformation(size[0] / 2, size[1] / 2, 0, 0, code);
    i->InvokeEvent(vtkCommand::KeyPressEvent);
    i->InvokeEvent(vtkCommand::CharEvent);
    i->InvokeEvent(vtkCommand::KeyReleaseEvent);
  }

  // Where a world point lands in a view, in VTK display pixels.
  static glm::ivec2 to_display(vtkRenderer* r, const glm::dvec3& p) {
    r->SetWorldPoint(p.x, p.y, p.z, 1.0);
    r->WorldToDisplay();
    double d[3];
    r->GetDisplayPoint(d);
    return {static_cast<int>(std::lround(d[0])), static_cast<int>(std::lround(d[1]))};
  }

  static std::array<double, 3> position(vtkCamera* c) {
    double p[3];
    c->GetPosition(p);
    return {p[0], p[1], p[2]};
  }

  static std::size_t lit_pixels(const Frame& f) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      n += (f.rgba[4 * i] | f.rgba[4 * i + 1] | f.rgba[4 * i + 2]) > 8 ? 1 : 0;
    }
    return n;
  }

 private slots:
  void initTestCase() {
    SceneInput input = head_input();
    centre_ = input.volume->center_world();
    first_substances_ = input.substances;
    radius_ = input.volume->bounding_radius_mm();
    window_ = std::make_unique<MainWindow>(std::move(input));
    // The suite edits the scene; closing it at the end must not wait on a dialog.
    window_->set_unsaved_prompt([] { return MainWindow::UnsavedAnswer::Discard; });
    window_->resize(1200, 700);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    window_->render_all();
    QVERIFY(window_->bsr_frame().width > 0);  // BSR's picture does not wait for VTK's views
    window_->wait_for_views();
    QVERIFY(window_->vtk_views_ready());
    // The comparison layout hides the three orthogonal slices: they have made no image yet,
    // not even a first one (they make it when four-up shows them: fourUpSlicesShareTheCrosshair).
    for (auto axis : {app::SliceAxis::Axial, app::SliceAxis::Coronal, app::SliceAxis::Sagittal}) {
      QVERIFY(!window_->slice_view(axis)->isVisible());
      QCOMPARE(window_->slice_view(axis)->slice().width, 0);
    }
  }

  // The paper's polygon cut (View > Cut inside the rectangle only); the whole-plane cut's own
  // move is theCutReachesAsFarInEveryView's.
  void planeMoveOnlyRecompositesInsideThePolygon() {
    window_->model().set_cut_extent(ClipExtent::Polygon);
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
    window_->model().set_cut_extent(ClipExtent::WholePlane);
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
    // The window keeps its old views until the new ones land, and frees them then.
    QVERIFY(window_->vtk_options(MainWindow::kRaycast).method == vtk::VtkMethod::RaycastCpu);
    const std::weak_ptr<const vtk::VtkView> old_raycast = window_->vtk_view(MainWindow::kRaycast);
    QVERIFY(!old_raycast.expired());
    window_->wait_for_views();
    QVERIFY(old_raycast.expired());
    // Built on a worker, not on this (the GUI) thread.
    QVERIFY(window_->last_rebuild_thread() != std::thread::id());
    QVERIFY(window_->last_rebuild_thread() != std::this_thread::get_id());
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
    window_->set_prop_transform(bsr::app::ShownProp::Wand, t);
    window_->set_prop_visible(bsr::app::ShownProp::Frame, true);
    const Stats& s1 = window_->bsr_stats();
    for (std::size_t st = 0; st < kStageCount; ++st) {
      QCOMPARE(s1.stages[st].runs, s0.stages[st].runs);
    }
  }

  void messagesAndThePointerReadoutAreVisible() {
    // A long tracking status must not take the status bar's room for messages.
    auto* tracking = window_->findChild<QLabel*>("tracking_status");
    QVERIFY(tracking != nullptr);
    tracking->setText(QString("tracking: ") + QString("replay demo.csv, ").repeated(20));
    table()->edit(1, SubstanceTable::kOpacity, "2.5");  // refused, with the reason
    QCoreApplication::processEvents();
    QStatusBar* bar = window_->statusBar();
    QVERIFY2(bar->currentMessage().contains("opacity"), qPrintable(bar->currentMessage()));
    QVERIFY(tracking->width() <= 420);
    // The message is drawn: text pixels in the bar's left third, against its background.
    const QImage image = bar->grab().toImage();
    std::map<QRgb, int> histogram;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width() / 3; ++x) ++histogram[image.pixel(x, y)];
    }
    QRgb background = 0;
    int most = 0;
    for (const auto& [rgb, n] : histogram) {
      if (n > most) most = n, background = rgb;
    }
    int text = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width() / 3; ++x) text += image.pixel(x, y) != background ? 1 : 0;
    }
    QVERIFY2(text > 40, qPrintable(QString("%1 text pixels in the message area").arg(text)));

    // The pointer over the head: its own line names substance, voxel, mm and intensity, and a
    // status message does not replace it.
    window_->render_all();
    vtkRenderWindowInteractor* i = window_->render_window(MainWindow::kBsr)->GetInteractor();
    int* size = window_->render_window(MainWindow::kBsr)->GetSize();
    i->SetEventInformation(size[0] / 2, size[1] / 2);
    i->InvokeEvent(vtkCommand::MouseMoveEvent);
    const QString readout = window_->readout();
    QVERIFY2(readout.contains("voxel") && readout.contains("mm (LPS)"), qPrintable(readout));
    table()->edit(1, SubstanceTable::kOpacity, "3");
    QCOMPARE(window_->readout(), readout);
    tracking->setText(QString());

    // A reader's warnings are shown when the window opens.
    SceneInput warned = head_input();
    warned.warnings = {"labels.nii: no sform or qform; the bare pixdim is used"};
    MainWindow other(std::move(warned));
    QVERIFY2(other.statusBar()->currentMessage().contains("the bare pixdim is used"),
             qPrintable(other.statusBar()->currentMessage()));
  }

  void aSessionWithAFartherCameraOpensWithPictures() {
    window_->render_all();
    app::Session s = window_->session();
    // Ten times as far along the same line of sight: a parallel view shows the same picture,
    // but the clipping range of the camera before it holds nothing at that distance.
    s.camera_position = s.camera_focal_point + 10.0 * (s.camera_position - s.camera_focal_point);
    s.view_options = app::SessionViewOptions{};
    s.view_options->marching_cubes = true;
    s.view_options->sample_distance_voxels = 1.0;
    MainWindow other(head_input());
    other.resize(900, 400);
    other.show();
    QVERIFY(QTest::qWaitForWindowExposed(&other));
    other.render_all();
    other.apply_session(s);
    other.wait_for_views();
    other.render_all();
    for (int v : {MainWindow::kRaycast, MainWindow::kSurface}) {
      const Frame f = vtk::read_window(other.render_window(v));
      QVERIFY2(lit_pixels(f) > f.pixel_count() / 20,
               qPrintable(QString("%1: %2 of %3 pixels lit")
                              .arg(bsr::app::ViewSet::kViewNames[v])
                              .arg(lit_pixels(f))
                              .arg(f.pixel_count())));
    }
    // The views' options came back with it.
    QVERIFY(other.vtk_options(MainWindow::kSurface).marching_cubes);
    QCOMPARE(other.vtk_options(MainWindow::kRaycast).sample_distance_voxels, 1.0);
    QVERIFY(!other.model().modified());
  }

  void captionsKeepTheLastFrameThatDidWork() {
    window_->set_plane(centre_ + glm::dvec3(-radius_, 7, -radius_),
                       centre_ + glm::dvec3(radius_, 7, -radius_),
                       centre_ + glm::dvec3(-radius_, 7, radius_));
    window_->render_all();
    const QString stages = window_->stage_line();
    const QString caption = window_->caption(MainWindow::kBsr);
    QVERIFY2(stages.contains(QRegularExpression("compositing [1-9][0-9]*x")), qPrintable(stages));
    // Nothing changed: BSR hands back the frame it holds, and the line still shows the frame
    // that did the work, not "0x" and "0.0 ms".
    window_->render_all();
    QCOMPARE(window_->stage_line(), stages);
    QCOMPARE(window_->caption(MainWindow::kBsr), caption);
    QVERIFY2(!caption.contains(" 0.0 ms"), qPrintable(caption));
  }

  // View > Cut the whole plane / inside the rectangle only: one choice for every view. The
  // whole plane (the default) opens the head far beyond a small rectangle; the polygon opens
  // only the rectangle's projection, in the ray cast too.
  void theCutReachesAsFarInEveryView() {
    const double h = 0.3 * radius_;
    window_->set_plane(centre_ + glm::dvec3(-h, 0, -h), centre_ + glm::dvec3(h, 0, -h),
                       centre_ + glm::dvec3(-h, 0, h));
    QVERIFY(window_->model().cut_extent() == ClipExtent::WholePlane);
    auto* whole = window_->findChild<QAction*>("cut_whole-plane");
    auto* polygon = window_->findChild<QAction*>("cut_polygon");
    QVERIFY(whole && polygon && whole->isChecked() && !polygon->isChecked());
    window_->render_all();
    // A move of the whole plane, too, only recomposites (and re-splats behind the cut).
    const Stats s0 = window_->bsr_stats();
    window_->set_plane(centre_ + glm::dvec3(-h, 3, -h), centre_ + glm::dvec3(h, 3, -h),
                       centre_ + glm::dvec3(-h, 3, h));
    window_->render_all();
    QCOMPARE(runs(window_->bsr_stats(), Stage::Projection), runs(s0, Stage::Projection));
    QCOMPARE(runs(window_->bsr_stats(), Stage::Shading), runs(s0, Stage::Shading));
    QVERIFY(runs(window_->bsr_stats(), Stage::Compositing) > runs(s0, Stage::Compositing));
    const Frame bsr_whole = window_->bsr_frame();
    const Frame surf_whole = vtk::read_window(window_->render_window(MainWindow::kSurface));
    const Frame ray_whole = vtk::read_window(window_->render_window(MainWindow::kRaycast));
    polygon->trigger();
    QVERIFY(window_->model().cut_extent() == ClipExtent::Polygon);
    QVERIFY(whole->isChecked() == false);
    window_->render_all();
    const Frame bsr_polygon = window_->bsr_frame();
    const Frame surf_polygon = vtk::read_window(window_->render_window(MainWindow::kSurface));
    const Frame ray_polygon = vtk::read_window(window_->render_window(MainWindow::kRaycast));
    // The pixels each view changed between the two: the head's section outside the rectangle.
    const auto changed = [](const Frame& a, const Frame& b) {
      std::size_t n = 0;
      for (std::size_t p = 0; p < a.pixel_count(); ++p) {
        n += std::equal(&a.rgba[4 * p], &a.rgba[4 * p + 3], &b.rgba[4 * p]) ? 0 : 1;
      }
      return n;
    };
    const std::size_t bsr_changed = changed(bsr_whole, bsr_polygon);
    const std::size_t surf_changed = changed(surf_whole, surf_polygon);
    const std::size_t ray_changed = changed(ray_whole, ray_polygon);
    const std::size_t head = lit_pixels(bsr_whole);
    qInfo(
        "the polygon cut changed %zu BSR, %zu surface and %zu ray cast pixels; the head "
        "covers %zu",
        bsr_changed, surf_changed, ray_changed, head);
    // Measured on llvmpipe: 2730 BSR, 2788 surface and 3022 ray cast pixels of the head's 4509
    // lit ones.
    QVERIFY(bsr_changed > head / 4);
    QVERIFY(surf_changed > head / 4);
    QVERIFY(ray_changed > head / 4);
    QVERIFY(!window_->caption(MainWindow::kRaycast).contains("whole plane"));
    QVERIFY(window_->model().modified());
    whole->trigger();
    QVERIFY(window_->model().cut_extent() == ClipExtent::WholePlane);
  }

  void aDragOnThePlaneTurnsTheCameraUnlessShiftIsHeld() {
    const double h = 0.4 * radius_;
    window_->set_plane(centre_ + glm::dvec3(-h, 0, -h), centre_ + glm::dvec3(h, 0, -h),
                       centre_ + glm::dvec3(-h, 0, h));
    window_->render_all();
    vtkRenderWindow* rw = window_->render_window(MainWindow::kBsr);
    vtkRenderWindowInteractor* i = rw->GetInteractor();
    vtkRenderer* r = window_->view_renderer(MainWindow::kBsr);
    const app::PlaneRect plane = window_->model().plane();
    // At the rectangle's centre, where the widget's arrows stand and a user grabs the head.
    const glm::ivec2 c = to_display(r, centre_);
    auto camera0 = position(window_->camera());
    drag(i, c.x, c.y, 60, 0, false);
    QVERIFY(window_->model().plane() == plane);
    QVERIFY(position(window_->camera()) != camera0);

    // Shift-drag on the outline (the middle of its lower edge) moves the plane, not the camera.
    const glm::ivec2 edge = to_display(r, centre_ + glm::dvec3(0, 0, -h));
    camera0 = position(window_->camera());
    drag(i, edge.x, edge.y, 0, 30, true);
    QVERIFY(!(window_->model().plane() == plane));
    QVERIFY(position(window_->camera()) == camera0);

    // A corner handle resizes it without Shift.
    const app::PlaneRect moved = window_->model().plane();
    const glm::ivec2 corner = to_display(r, moved.point1);
    auto* pw = static_cast<vtkBSRPlaneWidget*>(window_->plane_widget(MainWindow::kBsr));
    QVERIFY(pw->Pick(corner.x, corner.y) == vtkBSRPlaneWidget::Target::Handle);
    drag(i, corner.x, corner.y, 25, 25, false);
    QVERIFY(!(window_->model().plane() == moved));
    QVERIFY(position(window_->camera()) == camera0);

    // Locked, even a Shift-drag on the outline leaves the plane alone.
    window_->set_plane_locked(true);
    const app::PlaneRect locked = window_->model().plane();
    const glm::ivec2 e2 =
        to_display(r, 0.5 * (locked.origin + locked.point1));  // the lower edge again
    drag(i, e2.x, e2.y, 0, 30, true);
    QVERIFY(window_->model().plane() == locked);
    window_->set_plane_locked(false);
  }

  void aDoubleClickEditsEverySelectedRow() {
    SubstanceTable* t = table();
    t->clearSelection();
    for (int row : {1, 2, 3}) t->item(row, SubstanceTable::kDiffuse)->setSelected(true);
    t->scrollToItem(t->item(2, SubstanceTable::kDiffuse));
    const QPoint at = t->visualItemRect(t->item(2, SubstanceTable::kDiffuse)).center();
    QVERIFY(t->itemAt(at) == t->item(2, SubstanceTable::kDiffuse));
    // A double click as the window system delivers it: press, release, double click.
    QTest::mouseClick(t->viewport(), Qt::LeftButton, Qt::NoModifier, at);
    QTest::mouseDClick(t->viewport(), Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(t->selectedItems().size(), 3);
    auto* editor = t->viewport()->findChild<QLineEdit*>();
    QVERIFY2(editor != nullptr, "the double click opened no editor");
    editor->selectAll();
    QTest::keyClicks(editor, "0.45");
    QTest::keyClick(editor, Qt::Key_Return);
    QCoreApplication::processEvents();  // the delegate commits on a queued call
    for (std::size_t row : {1u, 2u, 3u}) {
      QCOMPARE(window_->model().substances()[row].diffuse, 0.45f);
    }
    QVERIFY(window_->model().substances()[4].diffuse != 0.45f);
    t->clearSelection();
  }

  void keysDoNotDesynchroniseTheViews() {
    window_->render_all();
    vtkRenderWindowInteractor* surface =
        window_->render_window(MainWindow::kSurface)->GetInteractor();
    auto wireframes = [&] {
      vtkActorCollection* actors = window_->view_renderer(MainWindow::kSurface)->GetActors();
      actors->InitTraversal();
      int n = 0;
      while (vtkActor* a = actors->GetNextActor()) {
        n += a->GetProperty()->GetRepresentation() == VTK_WIREFRAME ? 1 : 0;
      }
      return n;
    };
    const int wireframe = wireframes();
    // w (wireframe), 3 (stereo) and i (the plane widget) in one view: nothing changes.
    for (char k : {'w', '3', 'i'}) key(surface, k);
    QCOMPARE(wireframes(), wireframe);
    QCOMPARE(window_->render_window(MainWindow::kSurface)->GetStereoRender(), 0);
    QCOMPARE(window_->plane_widget(MainWindow::kSurface)->GetEnabled(), 1);

    // r fits the volume, not the wand far outside it.
    auto far = vtkSmartPointer<vtkTransform>::New();
    far->Translate(centre_.x, centre_.y - 5.0 * radius_, centre_.z);
    window_->set_prop_transform(bsr::app::ShownProp::Wand, far);
    window_->set_prop_visible(bsr::app::ShownProp::Wand, true);
    window_->camera()->SetParallelScale(3.0 * radius_);
    key(window_->render_window(MainWindow::kRaycast)->GetInteractor(), 'r');
    const double fitted = window_->camera()->GetParallelScale();
    QVERIFY2(fitted < 1.5 * radius_,
             qPrintable(QString("scale %1, volume radius %2").arg(fitted).arg(radius_)));
    // What fitting every visible prop gives, for comparison: the wand makes the head small.
    window_->view_renderer(MainWindow::kRaycast)->ResetCamera();
    QVERIFY(window_->camera()->GetParallelScale() > 2.0 * fitted);
    window_->fit_camera();
    window_->set_prop_transform(bsr::app::ShownProp::Wand, vtkSmartPointer<vtkTransform>::New());
    window_->render_all();
  }

  void closingAsksAboutUnsavedChanges() {
    MainWindow other(head_input());
    other.show();
    QVERIFY(QTest::qWaitForWindowExposed(&other));
    int asked = 0;
    auto answer = MainWindow::UnsavedAnswer::Cancel;
    other.set_unsaved_prompt([&] {
      ++asked;
      return answer;
    });
    // Turning the camera is not an edit.
    other.camera()->Azimuth(20.0);
    other.render_all();
    QVERIFY(other.close());
    QCOMPARE(asked, 0);

    other.show();
    Substance s = other.model().substances()[1];
    s.opacity = 0.2f;
    other.set_substance(1, s);
    QVERIFY(!other.close());  // Cancel: the window stays
    QCOMPARE(asked, 1);
    QVERIFY(other.isVisible());
    answer = MainWindow::UnsavedAnswer::Discard;
    QVERIFY(other.close());
    QCOMPARE(asked, 2);

    // Saved: nothing to ask.
    other.show();
    s.opacity = 0.3f;
    other.set_substance(1, s);
    const QString path = QDir::temp().filePath("bsr_gui_test_close.json");
    other.save_session_to(path.toStdString());
    QVERIFY(other.close());
    QCOMPARE(asked, 2);
    QFile::remove(path);
  }

  // The toolbar's A..I buttons turn every view to that side (one camera), the views render
  // it, and Reset plane brings the plane back; every Table 1 column explains itself.
  void standardViewsAndResetsFromTheToolbar() {
    auto* anterior = window_->findChild<QAction*>("view_A");
    auto* superior = window_->findChild<QAction*>("view_S");
    auto* reset = window_->findChild<QAction*>("reset_plane");
    QVERIFY(anterior && superior && reset);
    anterior->trigger();
    window_->render_all();
    double d[3], up[3];
    window_->camera()->GetDirectionOfProjection(d);
    window_->camera()->GetViewUp(up);
    QVERIFY2(std::abs(d[1] - 1.0) < 1e-9, "from the front: looking along +y (posterior)");
    QVERIFY(std::abs(up[2] - 1.0) < 1e-9);
    QVERIFY(lit_pixels(window_->bsr_frame()) > window_->bsr_frame().pixel_count() / 20);
    for (int v : {MainWindow::kRaycast, MainWindow::kSurface}) {
      const Frame f = vtk::read_window(window_->render_window(v));
      QVERIFY2(lit_pixels(f) > f.pixel_count() / 20, bsr::app::ViewSet::kViewNames[v]);
    }
    superior->trigger();
    window_->render_all();
    window_->camera()->GetDirectionOfProjection(d);
    QVERIFY(std::abs(d[2] + 1.0) < 1e-9);  // from above, looking down

    window_->set_plane(centre_ + glm::dvec3(-5, 3, -5), centre_ + glm::dvec3(5, 3, -5),
                       centre_ + glm::dvec3(-5, 3, 5));
    QVERIFY(!(window_->model().plane() == window_->model().default_plane()));
    reset->trigger();
    QVERIFY(window_->model().plane() == window_->model().default_plane());

    auto* table = window_->findChild<SubstanceTable*>();
    QVERIFY(table);
    for (int c = 0; c < table->columnCount(); ++c) {
      QVERIFY2(!table->horizontalHeaderItem(c)->toolTip().isEmpty(),
               qPrintable(table->horizontalHeaderItem(c)->text()));
    }
  }

  // Hide all leaves BSR's frame empty and Show all brings every substance back, one edit
  // each; each row's volume in ml is its voxels times the voxel's volume.
  void showAllHideAllAndTheVolumeInMillilitres() {
    auto* hide = window_->findChild<QPushButton*>("hide_all");
    auto* show = window_->findChild<QPushButton*>("show_all");
    QVERIFY(hide && show);
    QTest::mouseClick(hide, Qt::LeftButton);
    window_->render_all();
    for (const Substance& s : window_->model().substances()) QVERIFY(!s.visible);
    QCOMPARE(lit_pixels(window_->bsr_frame()), std::size_t{0});
    QTest::mouseClick(show, Qt::LeftButton);
    window_->render_all();
    for (const Substance& s : window_->model().substances()) QVERIFY(s.visible);
    QVERIFY(lit_pixels(window_->bsr_frame()) > window_->bsr_frame().pixel_count() / 20);

    auto* t = table();
    const glm::dvec3 sp = window_->model().volume().spacing;
    for (int r = 0; r < t->rowCount(); ++r) {
      const double voxels = t->item(r, SubstanceTable::kVoxels)->text().toDouble();
      const double ml = t->item(r, SubstanceTable::kMillilitres)->text().toDouble();
      QVERIFY(voxels > 0);
      QVERIFY2(std::abs(ml - voxels * sp.x * sp.y * sp.z / 1000.0) <= 0.005,
               qPrintable(t->item(r, SubstanceTable::kName)->text()));
    }
  }

  // File > Open label map with intensity image asks for both files at once (one scene: the
  // substances from the labels, the normals and the cut from the intensities), and the recent
  // menu's entries ask for a scene or a session as they were opened.
  void openingAPairAndTheRecentMenu() {
    std::vector<app::SceneOptions> scenes;
    std::vector<QString> sessions;
    const auto a = QObject::connect(window_.get(), &MainWindow::openRequested, window_.get(),
                                    [&](const app::SceneOptions& o) { scenes.push_back(o); });
    const auto b = QObject::connect(window_.get(), &MainWindow::sessionOpenRequested, window_.get(),
                                    [&](const QString& p) { sessions.push_back(p); });
    QVERIFY(window_->findChild<QAction*>("open_pair") != nullptr);
    window_->request_open_pair("/data/seg.nrrd", "/data/t1.nii.gz");
    QCOMPARE(static_cast<int>(scenes.size()), 1);
    QCOMPARE(static_cast<int>(scenes[0].files.size()), 1);
    QCOMPARE(QString::fromStdString(scenes[0].files[0]), QString("/data/seg.nrrd"));
    QCOMPARE(QString::fromStdString(scenes[0].intensity), QString("/data/t1.nii.gz"));
    QVERIFY(!scenes[0].phantom);

    app::RecentEntry pair;
    pair.labels = "/data/seg.nrrd";
    pair.intensity = "/data/t1.nii.gz";
    app::RecentEntry plan;
    plan.session = "/data/plan.json";
    window_->set_recent({pair, plan});
    auto* first = window_->findChild<QAction*>("recent_0");
    auto* second = window_->findChild<QAction*>("recent_1");
    QVERIFY(first && second && window_->findChild<QAction*>("recent_clear"));
    QVERIFY2(first->text().contains("seg.nrrd + t1.nii.gz"), qPrintable(first->text()));
    QVERIFY2(second->text().contains("plan.json (session)"), qPrintable(second->text()));
    first->trigger();
    second->trigger();
    QCOMPARE(static_cast<int>(scenes.size()), 2);
    QCOMPARE(QString::fromStdString(scenes[1].intensity), QString("/data/t1.nii.gz"));
    QCOMPARE(static_cast<int>(sessions.size()), 1);
    QCOMPARE(sessions[0], QString("/data/plan.json"));
    window_->set_recent({});
    QVERIFY(window_->findChild<QAction*>("recent_0") == nullptr);
    QObject::disconnect(a);
    QObject::disconnect(b);
  }

  // The slice's window/level: a right-drag across the panel moves the window (horizontal)
  // and the level (vertical) by the intensities' range over the panel's width, the grey
  // values follow, and the View menu's presets set theirs exactly.
  void sliceWindowLevelByRightDragAndPresets() {
    auto* panel = window_->findChild<SlicePanel*>("slice_plane");
    QVERIFY(panel != nullptr);
    app::SceneModel& model = window_->model();
    model.set_window_level(model.full_range());
    const app::WindowLevel start = model.window_level();
    const double range = model.full_range().window;
    const std::vector<std::uint8_t> before = window_->slice().rgba;
    const QPoint from(panel->width() / 2, panel->height() / 2);
    const QPoint to = from + QPoint(-panel->width() / 4, 20);
    const auto send = [&](QEvent::Type type, const QPoint& at, Qt::MouseButton button,
                          Qt::MouseButtons held) {
      QMouseEvent e(type, at, panel->mapToGlobal(at), button, held, Qt::NoModifier);
      QApplication::sendEvent(panel, &e);
    };
    send(QEvent::MouseButtonPress, from, Qt::RightButton, Qt::RightButton);
    send(QEvent::MouseMove, to, Qt::NoButton, Qt::RightButton);
    send(QEvent::MouseButtonRelease, to, Qt::RightButton, Qt::NoButton);
    const double per_pixel = range / panel->width();
    const app::WindowLevel got = model.window_level();
    QVERIFY2(
        std::abs(got.window - (start.window - (panel->width() / 4) * per_pixel)) <= 1e-9 * range,
        qPrintable(QString::number(got.window)));
    QVERIFY(std::abs(got.level - (start.level + 20 * per_pixel)) <= 1e-9 * range);
    // A narrower window: the slice changed, and its grey pixels spread further from mid-grey.
    const std::vector<std::uint8_t>& after = window_->slice().rgba;
    QCOMPARE(after.size(), before.size());
    QVERIFY(after != before);
    // A drag after the release does nothing.
    send(QEvent::MouseMove, from, Qt::NoButton, Qt::NoButton);
    QVERIFY(model.window_level() == got);

    auto* brain = window_->findChild<QAction*>("wl_brain");
    auto* full = window_->findChild<QAction*>("wl_full");
    QVERIFY(brain && full);
    brain->trigger();
    QVERIFY(model.window_level() == (app::WindowLevel{100.0, 50.0}));
    full->trigger();
    QVERIFY(model.window_level() == model.full_range());
  }

  // The substances' filter: by name (any case) or label number; rows keep their places, and
  // an edit after filtering reaches only rows the filter shows.
  void theSubstanceFilterFindsByNameOrLabel() {
    auto* filter = window_->findChild<QLineEdit*>("substance_filter");
    auto* t = table();
    QVERIFY(filter && t);
    const std::vector<Substance>& subs = window_->model().substances();
    const QString part = QString::fromStdString(subs[1].name).left(3).toUpper();
    filter->clear();
    QTest::keyClicks(filter, part);
    int shown = 0;
    for (int r = 0; r < t->rowCount(); ++r) {
      const bool match = QString::fromStdString(subs[static_cast<std::size_t>(r)].name)
                             .contains(part, Qt::CaseInsensitive);
      QCOMPARE(!t->isRowHidden(r), match);
      shown += match ? 1 : 0;
    }
    QVERIFY(shown >= 1 && shown < t->rowCount());
    filter->setText(QString::number(subs[2].label));
    for (int r = 0; r < t->rowCount(); ++r) {
      const Substance& s = subs[static_cast<std::size_t>(r)];
      const bool match = s.label == subs[2].label ||
                         QString::fromStdString(s.name).contains(QString::number(subs[2].label));
      QCOMPARE(!t->isRowHidden(r), match);
    }
    QVERIFY(t->selectedItems().isEmpty());
    filter->clear();
    for (int r = 0; r < t->rowCount(); ++r) QVERIFY(!t->isRowHidden(r));
  }

  // Edit > Undo and Redo: a table edit, Hide all and a preset each come back as they were,
  // and go again; a refused edit is not recorded; a loaded session clears the history.
  void undoAndRedoTheSubstancesEdits() {
    auto* undo = window_->findChild<QAction*>("undo");
    auto* redo = window_->findChild<QAction*>("redo");
    QVERIFY(undo && redo);
    // A fresh history: the tests before this one edited the same window.
    window_->apply_session(window_->session());
    QVERIFY(!undo->isEnabled());
    app::SceneModel& model = window_->model();
    const std::vector<Substance> start = model.substances();
    auto* t = table();
    t->edit(1, SubstanceTable::kOpacity, "0.25");
    QCOMPARE(model.substances()[1].opacity, 0.25f);
    QVERIFY(undo->isEnabled());
    const QString recorded = undo->text();
    t->edit(1, SubstanceTable::kOpacity, "7");  // refused: nothing recorded
    QCOMPARE(undo->text(), recorded);
    undo->trigger();
    QCOMPARE(model.substances()[1].opacity, start[1].opacity);
    QCOMPARE(t->item(1, SubstanceTable::kOpacity)->text().toFloat(), start[1].opacity);
    QVERIFY(redo->isEnabled());
    redo->trigger();
    QCOMPARE(model.substances()[1].opacity, 0.25f);

    QTest::mouseClick(window_->findChild<QPushButton*>("hide_all"), Qt::LeftButton);
    for (const Substance& s : model.substances()) QVERIFY(!s.visible);
    undo->trigger();
    for (std::size_t i = 0; i < start.size(); ++i) {
      QCOMPARE(model.substances()[i].visible, start[i].visible);
    }
    undo->trigger();  // the opacity edit too
    QCOMPARE(model.substances()[1].opacity, start[1].opacity);
    QVERIFY(!undo->isEnabled());

    app::Preset p;
    p.name = "test";
    app::PresetRule rule;
    rule.match = {""};  // matches every name
    rule.opacity = 0.5f;
    p.rules.push_back(rule);
    QVERIFY(window_->apply_preset(p) > 0);
    for (const Substance& s : model.substances()) QCOMPARE(s.opacity, 0.5f);
    undo->trigger();
    for (std::size_t i = 0; i < start.size(); ++i) {
      QCOMPARE(model.substances()[i].opacity, start[i].opacity);
    }
    redo->trigger();
    window_->apply_session(window_->session());
    QVERIFY(!undo->isEnabled() && !redo->isEnabled());
    undo->trigger();  // disabled: nothing happens
    for (const Substance& s : model.substances()) QCOMPARE(s.opacity, 0.5f);
    for (std::size_t i = 0; i < start.size(); ++i) window_->set_substance(i, start[i]);
  }

  // The visible and permeable columns are check boxes: a click toggles the substance, the
  // text follows, and typing still works.
  void visibilityAndPermeabilityAreCheckBoxes() {
    auto* t = table();
    app::SceneModel& model = window_->model();
    Substance s = model.substances()[2];
    s.visible = true;
    s.permeable = true;
    window_->set_substance(2, s);
    QTableWidgetItem* visible = t->item(2, SubstanceTable::kVisible);
    QTableWidgetItem* permeable = t->item(2, SubstanceTable::kPermeable);
    QVERIFY(visible->flags() & Qt::ItemIsUserCheckable);
    QCOMPARE(visible->checkState(), Qt::Checked);
    t->clearSelection();
    visible->setCheckState(Qt::Unchecked);  // what a click on the box does
    QVERIFY(!model.substances()[2].visible);
    QCOMPARE(t->item(2, SubstanceTable::kVisible)->text(), QString("no"));
    permeable->setCheckState(Qt::Unchecked);
    QVERIFY(!model.substances()[2].permeable);
    QVERIFY(!model.substances()[2].visible);  // the other column untouched
    t->edit(2, SubstanceTable::kVisible, "yes");
    QVERIFY(model.substances()[2].visible);
    QCOMPARE(t->item(2, SubstanceTable::kVisible)->checkState(), Qt::Checked);
    s.permeable = true;
    window_->set_substance(2, s);
    QCOMPARE(t->item(2, SubstanceTable::kPermeable)->checkState(), Qt::Checked);
  }

  // The label list sorts by a header click (again: reversed), on screen only, so an edit
  // still reaches its substance; the colour cell's double click picks a colour, for every
  // selected row, undoably.
  void theSubstanceListSortsAndPicksColours() {
    auto* t = table();
    app::SceneModel& model = window_->model();
    const std::vector<Substance> start = model.substances();
    QHeaderView* h = t->horizontalHeader();
    auto click_header = [&](int column) {
      const QPoint at(h->sectionViewportPosition(column) + h->sectionSize(column) / 2,
                      h->height() / 2);
      QTest::mouseClick(h->viewport(), Qt::LeftButton, {}, at);
    };
    auto names = [&] {
      QStringList out;
      for (int r : t->rows_on_screen()) out << t->item(r, SubstanceTable::kName)->text();
      return out;
    };
    std::vector<int> file_order(static_cast<std::size_t>(t->rowCount()));
    std::iota(file_order.begin(), file_order.end(), 0);
    t->scrollToTop();
    click_header(SubstanceTable::kName);
    QStringList sorted = names();
    QCOMPARE(sorted.size(), t->rowCount());
    for (int i = 1; i < sorted.size(); ++i) {
      QVERIFY2(QString::localeAwareCompare(sorted[i - 1], sorted[i]) <= 0, qPrintable(sorted[i]));
    }
    QCOMPARE(h->sortIndicatorSection(), int(SubstanceTable::kName));
    click_header(SubstanceTable::kName);  // again: descending
    QCOMPARE(h->sortIndicatorOrder(), Qt::DescendingOrder);
    QStringList reversed = names();
    std::reverse(reversed.begin(), reversed.end());
    QCOMPARE(reversed, sorted);
    t->sort_by(SubstanceTable::kVoxels, Qt::DescendingOrder);
    const std::vector<int> by_size = t->rows_on_screen();
    for (std::size_t i = 1; i < by_size.size(); ++i) {
      QVERIFY(t->item(by_size[i - 1], SubstanceTable::kVoxels)->text().toLongLong() >=
              t->item(by_size[i], SubstanceTable::kVoxels)->text().toLongLong());
    }
    QVERIFY(by_size != file_order);  // the head phantom's sizes are not in label order
    // Sorted, row r is still substance r: the top row's edit reaches its own substance.
    const int top = by_size.front();
    t->edit(top, SubstanceTable::kOpacity, "0.375");
    QCOMPARE(model.substances()[static_cast<std::size_t>(top)].opacity, 0.375f);
    QCOMPARE(t->item(top, SubstanceTable::kLabel)->text(),
             QString::number(model.substances()[static_cast<std::size_t>(top)].label));
    // The filter and the order together: only the matching rows, still in order.
    window_->findChild<QLineEdit*>("substance_filter")
        ->setText(QString::number(start[static_cast<std::size_t>(top)].label));
    QVERIFY(!t->rows_on_screen().empty());
    QCOMPARE(t->rows_on_screen().front(), top);
    window_->findChild<QLineEdit*>("substance_filter")->clear();
    t->sort_by(SubstanceTable::kLabel, Qt::AscendingOrder);  // back to the file's order
    QCOMPARE(t->rows_on_screen(), file_order);

    // The colour picker, answered without a dialog: cancelled, then a colour.
    QColor answer;  // invalid: the user cancelled
    int asked = 0;
    t->set_colour_chooser([&](const QColor&) {
      ++asked;
      return answer;
    });
    QTableWidgetItem* cell = t->item(1, SubstanceTable::kColour);
    t->clearSelection();
    t->scrollToItem(cell);
    QTest::mouseDClick(t->viewport(), Qt::LeftButton, {}, t->visualItemRect(cell).center());
    QCOMPARE(asked, 1);
    QCOMPARE(model.substances()[1].colour, start[1].colour);
    answer = QColor("#204060");
    QTest::mouseDClick(t->viewport(), Qt::LeftButton, {}, t->visualItemRect(cell).center());
    QCOMPARE(asked, 2);
    const glm::vec3 picked(0x20 / 255.0f, 0x40 / 255.0f, 0x60 / 255.0f);
    QVERIFY(glm::all(glm::epsilonEqual(model.substances()[1].colour, picked, 1e-6f)));
    QCOMPARE(t->item(1, SubstanceTable::kColour)->text(), QString("#204060"));
    // Several selected: the colour goes to each.
    answer = QColor("#a0c0e0");
    for (int row : {2, 3, 4}) t->item(row, SubstanceTable::kColour)->setSelected(true);
    t->choose_colour(3);
    for (std::size_t i : {2u, 3u, 4u}) {
      QCOMPARE(t->item(static_cast<int>(i), SubstanceTable::kColour)->text(), QString("#a0c0e0"));
    }
    QCOMPARE(model.substances()[5].colour, start[5].colour);
    window_->findChild<QAction*>("undo")->trigger();
    for (std::size_t i : {2u, 3u, 4u}) QCOMPARE(model.substances()[i].colour, start[i].colour);
    t->set_colour_chooser({});
    t->clearSelection();
    for (std::size_t i = 0; i < start.size(); ++i) window_->set_substance(i, start[i]);
  }

  // View > Layout > Four-up: the three orthogonal slices and BSR, the VTK views off screen
  // and idle. A click in a slice moves the crosshair (the other two slices follow, its own
  // image stays), the wheel steps a slice through the grid, the pointer is described, and a
  // click on a surface in the 3D view moves all three. Each slice matches its baseline.
  void fourUpSlicesShareTheCrosshair() {
    app::SceneModel& model = window_->model();
    auto* four_up = window_->findChild<QAction*>("layout_four_up");
    auto* comparison = window_->findChild<QAction*>("layout_comparison");
    QVERIFY(four_up && comparison && comparison->isChecked());
    model.set_crosshair(model.volume().center_world());
    four_up->trigger();
    QCOMPARE(model.layout(), app::Layout::FourUp);
    QVERIFY(four_up->isChecked() && !comparison->isChecked());
    QApplication::processEvents();
    SlicePanel* axial = window_->slice_view(app::SliceAxis::Axial);
    SlicePanel* coronal = window_->slice_view(app::SliceAxis::Coronal);
    SlicePanel* sagittal = window_->slice_view(app::SliceAxis::Sagittal);
    for (SlicePanel* p : {axial, coronal, sagittal}) {
      QVERIFY(p->isVisible());
      QVERIFY(p->width() > 100 && p->height() > 100);
      QVERIFY(p->slice().width > 0);  // made when shown
    }
    // The VTK views render nothing while they are off screen.
    int vtk_renders = 0;
    vtkNew<vtkCallbackCommand> count;
    count->SetClientData(&vtk_renders);
    count->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
    for (int v : {MainWindow::kRaycast, MainWindow::kSurface}) {
      window_->render_window(v)->AddObserver(vtkCommand::EndEvent, count);
    }
    window_->render_all();
    QCOMPARE(vtk_renders, 0);

    // Baselines of the three slices through the volume's centre (the 3D quadrant is BSR's
    // frame, whose baselines are tests/baselines/phantom_bsr.png and frog_bsr.png), of the
    // substances as the window opened (the tests before this one edit them).
    std::vector<std::size_t> all(first_substances_.size());
    std::iota(all.begin(), all.end(), 0);
    model.set_substances(all, first_substances_);
    model.set_window_level(model.full_range());
    const char* const names[] = {"fourup_axial", "fourup_coronal", "fourup_sagittal"};
    for (int a = 0; a < app::kSliceAxisCount; ++a) {
      const test::BaselineResult r =
          test::compare_with_baseline(window_->slice_view(static_cast<app::SliceAxis>(a))->slice(),
                                      names[a], QDir::currentPath().toStdString());
      QVERIFY2(r.passed, r.message.c_str());
    }

    // A click in the axial slice: x and y move there, z stays; the coronal and sagittal
    // slices move with it, the axial image is the one it was.
    const glm::dvec3 start = model.crosshair();
    const glm::dvec3 target = start + glm::dvec3(24.0, -30.0, 0.0);
    const std::vector<std::uint8_t> axial_before = axial->slice().rgba;
    const std::vector<std::uint8_t> coronal_before = coronal->slice().rgba;
    const app::PlaneRect sagittal_before = sagittal->rect();
    const QPoint at = axial->position_of(target);
    QTest::mouseClick(axial, Qt::LeftButton, {}, at);
    const QRect shown = axial->pixmap(Qt::ReturnByValue).rect();
    const double mm_per_px =
        glm::length(axial->rect().point1 - axial->rect().origin) / std::max(1, shown.width());
    const glm::dvec3 got = model.crosshair();
    QVERIFY2(std::abs(got.x - target.x) <= mm_per_px && std::abs(got.y - target.y) <= mm_per_px,
             qPrintable(QString("%1 %2").arg(got.x).arg(got.y)));
    QCOMPARE(got.z, start.z);
    QVERIFY(axial->slice().rgba == axial_before);
    QVERIFY(coronal->slice().rgba != coronal_before);
    QCOMPARE(coronal->rect().origin.y, got.y);
    QVERIFY(!(sagittal->rect() == sagittal_before));
    QCOMPARE(sagittal->rect().origin.x, got.x);

    // The wheel: one notch is one of the grid's slices (2 mm here), up toward superior.
    const double step = app::slice_step_mm(model.volume(), app::SliceAxis::Axial);
    QCOMPARE(step, 2.0);
    QWheelEvent wheel(QPointF(at), QPointF(axial->mapToGlobal(at)), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(axial, &wheel);
    QCOMPARE(model.crosshair().z, start.z + step);
    QCOMPARE(axial->rect().origin.z, start.z + step);

    // The pointer over a slice: the readout names what is under it.
    QMouseEvent hover(QEvent::MouseMove, at, axial->mapToGlobal(at), Qt::NoButton, Qt::NoButton,
                      Qt::NoModifier);
    QApplication::sendEvent(axial, &hover);
    QVERIFY2(window_->readout().contains("mm (LPS)"), qPrintable(window_->readout()));
    QCOMPARE(window_->readout(), "pointer: " + axial->describe(at));

    // A click (no drag) on a surface in the BSR view: the crosshair goes to that voxel.
    window_->render_all();
    const Frame& f = window_->bsr_frame();
    int px = -1, py = -1;
    for (int y = f.height / 2; y < f.height && px < 0; ++y) {
      for (int x = f.width / 2; x < f.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
        if (f.substance[i] >= 0 && f.voxel[i] >= 0) {
          px = x;
          py = y;
          break;
        }
      }
    }
    QVERIFY(px >= 0);
    const std::int64_t voxel = f.voxel[static_cast<std::size_t>(py) * f.width + px];
    const Volume& vol = model.volume();
    const glm::dvec3 expected =
        vol.index_to_world(glm::dvec3(static_cast<double>(voxel % vol.dims[0]),
                                      static_cast<double>((voxel / vol.dims[0]) % vol.dims[1]),
                                      static_cast<double>(voxel / (vol.dims[0] * vol.dims[1]))));
    vtkRenderWindowInteractor* i = window_->render_window(MainWindow::kBsr)->GetInteractor();
    i->SetEventInformation(px, f.height - 1 - py, 0, 0);
    i->InvokeEvent(vtkCommand::LeftButtonPressEvent);
    i->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
    QVERIFY2(
        model.crosshair() == expected,
        qPrintable(QString("crosshair %1 %2 %3, the voxel at %4 %5 %6 (frame %7x%8, window %9x%10)")
                       .arg(model.crosshair().x)
                       .arg(model.crosshair().y)
                       .arg(model.crosshair().z)
                       .arg(expected.x)
                       .arg(expected.y)
                       .arg(expected.z)
                       .arg(f.width)
                       .arg(f.height)
                       .arg(window_->render_window(MainWindow::kBsr)->GetSize()[0])
                       .arg(window_->render_window(MainWindow::kBsr)->GetSize()[1])));
    QCOMPARE(axial->rect().origin.z, expected.z);
    QCOMPARE(coronal->rect().origin.y, expected.y);
    QCOMPARE(sagittal->rect().origin.x, expected.x);

    // The four-up screenshot is the views' area as it is on screen, BSR's pane included: the
    // render window is a native window Qt's grab leaves blank, so its pixels must be BSR's
    // (the props and the orientation cube cover a few of them). The plane widget draws over
    // everything (ViewSet's widget layer) and would cover its outline's length of them: it is
    // off for the shot.
    window_->plane_widget(MainWindow::kBsr)->Off();
    window_->render_all();
    const QString shot = QDir::temp().filePath("bsr_fourup.png");
    QFile::remove(shot);
    window_->save_screenshot(shot.toStdString());
    window_->plane_widget(MainWindow::kBsr)->On();
    const Frame png = vtk::read_png(shot.toStdString());
    QVERIFY(png.width > 2 * axial->width() && png.height > 2 * axial->height() - 10);
    QFile::remove(shot);
    ViewPane* bsr_pane = nullptr;
    for (ViewPane* pane : window_->findChildren<ViewPane*>()) {
      if (pane->window() == window_->render_window(MainWindow::kBsr)) bsr_pane = pane;
    }
    QVERIFY(bsr_pane && bsr_pane->isVisible());
    const QPoint pane_at = bsr_pane->view_widget()->mapTo(bsr_pane->parentWidget(), QPoint(0, 0));
    const Frame& bsr = window_->bsr_frame();
    std::size_t covered = 0, in_shot = 0;
    for (int y = 0; y < bsr.height; ++y) {
      for (int x = 0; x < bsr.width; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * bsr.width + x;
        if (bsr.substance[k] < 0) continue;
        ++covered;
        const int sx = pane_at.x() + x, sy = pane_at.y() + y;
        if (sx >= png.width || sy >= png.height) continue;
        const std::size_t o = static_cast<std::size_t>(sy) * png.width + sx;
        in_shot += std::memcmp(&png.rgba[4 * o], &bsr.rgba[4 * k], 3) == 0 ? 1 : 0;
      }
    }
    // Measured 3,063 of 3,135 (97.7 %) on 2026-12-23 with the widget on, 1,730 of 1,744
    // (99.2 %) on 2026-12-24 with it off; 0 with the render windows left out.
    qInfo("four-up screenshot: %zu of BSR's %zu covered pixels", in_shot, covered);
    QVERIFY2(covered > 1000 && in_shot > covered * 95 / 100,
             qPrintable(QString("BSR's %1 covered pixels, %2 of them in the screenshot")
                            .arg(covered)
                            .arg(in_shot)));

    for (int v : {MainWindow::kRaycast, MainWindow::kSurface}) {
      window_->render_window(v)->RemoveObserver(count);
    }
    comparison->trigger();
    QCOMPARE(model.layout(), app::Layout::Comparison);
    QVERIFY(!axial->isVisible());
    window_->render_all();
    window_->wait_for_views();
  }

  // The toolbar's label fill lays each visible substance's colour over the slices at that
  // opacity: the background stays, and at 100 the inside of a substance is its colour.
  void theLabelFillLaysTheColoursOverTheSlices() {
    app::SceneModel& model = window_->model();
    auto* fill = window_->findChild<QSlider*>("slice_fill");
    QVERIFY(fill);
    fill->setValue(0);
    QCOMPARE(model.slice_fill(), 0.0f);
    const Frame before = window_->slice();
    fill->setValue(100);
    QCOMPARE(model.slice_fill(), 1.0f);
    const Frame& after = window_->slice();
    QCOMPARE(after.rgba.size(), before.rgba.size());
    std::size_t changed = 0, coloured = 0;
    for (std::size_t i = 0; i < after.pixel_count(); ++i) {
      const bool differs = std::memcmp(&after.rgba[4 * i], &before.rgba[4 * i], 3) != 0;
      const std::int32_t s = after.substance[i];
      if (s < 0) {
        QVERIFY(!differs);  // the background is the intensities'
        continue;
      }
      changed += differs ? 1 : 0;
      const glm::vec3 c = model.substances()[static_cast<std::size_t>(s)].colour;
      bool is_colour = true;
      for (int k = 0; k < 3; ++k) {
        is_colour = is_colour && std::abs(after.rgba[4 * i + k] - std::lround(255.0f * c[k])) <= 1;
      }
      coloured += is_colour ? 1 : 0;
    }
    QVERIFY(changed > after.pixel_count() / 10);
    // Every substance pixel is its colour at full fill (the outlines were already).
    std::size_t inside = 0;
    for (std::size_t i = 0; i < after.pixel_count(); ++i) inside += after.substance[i] >= 0;
    QCOMPARE(coloured, inside);
    QVERIFY_EXCEPTION_THROWN(model.set_slice_fill(1.5f), Error);
    fill->setValue(0);
    QVERIFY(window_->slice().rgba == before.rgba);
  }

  // File > Open DICOM series: a folder of two series (written by GDCM's writer) offers both,
  // and the one chosen is asked for as the intensity image with the label map given;
  // cancelling asks for nothing; a folder without a series says why in a warning.
  void openADicomSeriesChoosesAmongSeveral() {
    const QString folder = QDir::temp().filePath("bsr_gui_dicom");
    QDir(folder).removeRecursively();
    QVERIFY(QDir().mkpath(folder));
    Volume v;
    v.dims[0] = 6;
    v.dims[1] = 5;
    v.dims[2] = 4;
    v.spacing = {1.0, 1.0, 2.0};
    v.intensity.assign(static_cast<std::size_t>(v.voxel_count()), 100.0f);
    for (const char* uid : {"1.2.3.7", "1.2.3.8"}) {
      test::DicomSeriesSpec spec;
      spec.series_uid = uid;
      spec.description = std::string("series ") + uid;
      spec.names.clear();
      for (int k = 0; k < 4; ++k) spec.names.push_back(std::string(uid) + "_" + std::to_string(k));
      test::write_dicom_series(v, folder.toStdString(), spec);
    }
    std::vector<app::SceneOptions> asked;
    const auto c = QObject::connect(window_.get(), &MainWindow::openRequested, window_.get(),
                                    [&](const app::SceneOptions& o) { asked.push_back(o); });
    QStringList offered;
    window_->set_series_chooser([&](const QStringList& items) {
      offered = items;
      return 1;
    });
    window_->request_open_dicom(folder, "labels.seg.nrrd");
    QCOMPARE(offered.size(), 2);
    QVERIFY(offered[0].contains("series 1.2.3.7") && offered[0].contains("CT, 4 files, 6x5"));
    QCOMPARE(asked.size(), std::size_t{1});
    const app::SceneOptions scene = asked.front();
    asked.clear();
    QCOMPARE(QString::fromStdString(scene.intensity), folder);
    QCOMPARE(scene.dicom_series, std::string("1.2.3.8"));
    QCOMPARE(scene.files, std::vector<std::string>{"labels.seg.nrrd"});
    window_->set_series_chooser([](const QStringList&) { return -1; });  // cancelled
    window_->request_open_dicom(folder, "");
    QVERIFY(asked.empty());
    // No series: a warning dialog naming why, and nothing asked for.
    QDir(folder).removeRecursively();
    QVERIFY(QDir().mkpath(folder));
    QString warned;
    QTimer::singleShot(0, [&] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        warned = box->text();
        box->close();
      }
    });
    window_->request_open_dicom(folder, "");
    QVERIFY2(warned.contains("holds no DICOM image series"), qPrintable(warned));
    QVERIFY(asked.empty());
    QObject::disconnect(c);
    window_->set_series_chooser({});
    QDir(folder).removeRecursively();
  }

  // The Ruler and Fiducial pointer modes: a drag in a slice lays a ruler of the length
  // dragged, a click places a fiducial, two clicks on surfaces in the 3D view lay a ruler
  // between their voxels; the Measurements dock lists them and deletes them; sessions keep them.
  void rulersAndFiducialsInTheSlicesAndIn3d() {
    app::SceneModel& model = window_->model();
    model.clear_measurements();
    model.set_layout(app::Layout::FourUp);
    QApplication::processEvents();
    SlicePanel* axial = window_->slice_view(app::SliceAxis::Axial);
    auto* ruler_mode = window_->findChild<QAction*>("pointer_ruler");
    auto* fiducial_mode = window_->findChild<QAction*>("pointer_fiducial");
    auto* crosshair_mode = window_->findChild<QAction*>("pointer_crosshair");
    QVERIFY(ruler_mode && fiducial_mode && crosshair_mode && crosshair_mode->isChecked());
    ruler_mode->trigger();
    QCOMPARE(model.pointer_mode(), app::PointerMode::Ruler);
    const glm::dvec3 c = model.crosshair();
    const glm::dvec3 p1 = c + glm::dvec3(-20.0, 10.0, 0.0);
    const glm::dvec3 p2 = c + glm::dvec3(25.0, -14.0, 0.0);
    const glm::dvec3 before = model.crosshair();
    QTest::mousePress(axial, Qt::LeftButton, {}, axial->position_of(p1));
    QMouseEvent move(QEvent::MouseMove, axial->position_of(p2),
                     axial->mapToGlobal(axial->position_of(p2)), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(axial, &move);
    QTest::mouseRelease(axial, Qt::LeftButton, {}, axial->position_of(p2));
    QCOMPARE(model.rulers().size(), std::size_t{1});
    QVERIFY(model.crosshair() == before);  // the crosshair stays in Ruler mode
    const QRect shown = axial->pixmap(Qt::ReturnByValue).rect();
    const double px = glm::length(axial->rect().point1 - axial->rect().origin) / shown.width();
    QVERIFY2(std::abs(model.rulers()[0].length_mm() - glm::length(p2 - p1)) <= 2.0 * px,
             qPrintable(QString::number(model.rulers()[0].length_mm())));
    auto* list = window_->findChild<QListWidget*>("measurements");
    QVERIFY(list);
    QCOMPARE(list->count(), 1);
    QVERIFY(list->item(0)->text().startsWith(
        QString("Ruler 1: %1 mm").arg(model.rulers()[0].length_mm(), 0, 'f', 1)));
    // A fiducial in the slice.
    fiducial_mode->trigger();
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->position_of(p1));
    QCOMPARE(model.fiducials().size(), std::size_t{1});
    QCOMPARE(model.fiducials()[0].name, std::string("F-1"));
    QVERIFY(glm::length(model.fiducials()[0].at - p1) <= 2.0 * px);
    QCOMPARE(list->count(), 2);
    // In 3D: a fiducial on the surface voxel clicked, then a ruler between two surfaces.
    window_->render_all();
    const Frame& f = window_->bsr_frame();
    std::vector<std::pair<int, int>> hits;
    for (int y = f.height / 3; y < f.height && hits.size() < 2; y += f.height / 6) {
      for (int x = f.width / 3; x < f.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
        if (f.substance[i] >= 0 && f.voxel[i] >= 0) {
          hits.emplace_back(x, y);
          break;
        }
      }
    }
    QCOMPARE(hits.size(), std::size_t{2});
    vtkRenderWindowInteractor* i = window_->render_window(MainWindow::kBsr)->GetInteractor();
    const auto click = [&](int x, int y) {
      i->SetEventInformation(x, f.height - 1 - y, 0, 0);
      i->InvokeEvent(vtkCommand::LeftButtonPressEvent);
      i->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
    };
    const auto voxel_at = [&](int x, int y) {
      const std::int64_t voxel = f.voxel[static_cast<std::size_t>(y) * f.width + x];
      const Volume& vol = model.volume();
      return vol.index_to_world(
          glm::dvec3(static_cast<double>(voxel % vol.dims[0]),
                     static_cast<double>((voxel / vol.dims[0]) % vol.dims[1]),
                     static_cast<double>(voxel / (vol.dims[0] * vol.dims[1]))));
    };
    const glm::dvec3 a = voxel_at(hits[0].first, hits[0].second);
    const glm::dvec3 b = voxel_at(hits[1].first, hits[1].second);
    // The surface point under the pixel, from BSR's depth: within the clicked voxel's reach
    // (its half diagonal, 2 mm voxels here), and not its centre.
    const double reach = std::sqrt(3.0);
    click(hits[0].first, hits[0].second);
    QCOMPARE(model.fiducials().size(), std::size_t{2});
    const glm::dvec3 on_a = model.fiducials()[1].at;
    QVERIFY2(glm::length(on_a - a) <= reach, qPrintable(QString::number(glm::length(on_a - a))));
    QVERIFY(on_a != a);
    ruler_mode->trigger();
    click(hits[0].first, hits[0].second);
    QCOMPARE(model.rulers().size(), std::size_t{1});  // waiting for the second end
    click(hits[1].first, hits[1].second);
    QCOMPARE(model.rulers().size(), std::size_t{2});
    QVERIFY(model.rulers()[1].a == on_a);
    QVERIFY(glm::length(model.rulers()[1].b - b) <= reach);
    QCOMPARE(list->count(), 4);
    // A fiducial's row is its name: edited there, the model's is renamed; an empty name is
    // refused and the row shows the name held.
    list->item(2)->setText("entry point");
    QApplication::processEvents();
    QCOMPARE(model.fiducials()[0].name, std::string("entry point"));
    list->item(2)->setText("  ");
    QApplication::processEvents();
    QCOMPARE(model.fiducials()[0].name, std::string("entry point"));
    QCOMPARE(list->item(2)->text(), QString("entry point"));
    // Sessions keep them; Delete removes the selected rows; Clear all the rest.
    const app::Session s = window_->session();
    QCOMPARE(s.rulers.size(), std::size_t{2});
    QCOMPARE(s.fiducials.size(), std::size_t{2});
    list->item(0)->setSelected(true);  // ruler 1
    list->item(3)->setSelected(true);  // the second fiducial
    QTest::mouseClick(window_->findChild<QPushButton*>("measurement_delete"), Qt::LeftButton);
    QCOMPARE(model.rulers().size(), std::size_t{1});
    QVERIFY(model.rulers()[0].a == on_a);
    QCOMPARE(model.fiducials().size(), std::size_t{1});
    QCOMPARE(model.fiducials()[0].name, std::string("entry point"));
    window_->apply_session(s);
    QCOMPARE(model.rulers().size(), std::size_t{2});
    QTest::mouseClick(window_->findChild<QPushButton*>("measurement_clear"), Qt::LeftButton);
    QVERIFY(model.rulers().empty() && model.fiducials().empty());
    QCOMPARE(list->count(), 0);
    crosshair_mode->trigger();
    model.set_layout(app::Layout::Comparison);
    window_->wait_for_views();
  }

  // The views are native child windows (view_pane.hpp): a file dragged onto one reaches
  // the window as anywhere else, and none of them multisamples (BSR's image is drawn pixel
  // for pixel; four samples cost llvmpipe about 10 ms a frame).
  void filesDroppedOnAViewOpenAndNoViewMultisamples() {
    const QString file = QDir::temp().filePath("bsr_dropped.nrrd");
    for (ViewPane* pane : window_->findChildren<ViewPane*>()) {
      QCOMPARE(pane->window()->GetMultiSamples(), 0);
      auto* stereo = qobject_cast<QVTKOpenGLStereoWidget*>(pane->view_widget());
      QVERIFY(stereo && stereo->embeddedOpenGLWindow());
      QVTKOpenGLWindow* gl = stereo->embeddedOpenGLWindow();
      QMimeData mime;
      mime.setUrls({QUrl::fromLocalFile(file)});
      QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
      enter.setAccepted(false);
      QCoreApplication::sendEvent(gl, &enter);
      QVERIFY(enter.isAccepted());
      std::vector<std::vector<std::string>> opened;
      const auto connection =
          connect(window_.get(), &MainWindow::openRequested, this,
                  [&](const app::SceneOptions& o) { opened.push_back(o.files); });
      QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
      QCoreApplication::sendEvent(gl, &drop);
      disconnect(connection);
      QCOMPARE(opened.size(), std::size_t{1});
      QCOMPARE(opened[0].size(), std::size_t{1});
      QCOMPARE(QString::fromStdString(opened[0][0]), file);
    }
  }

  void cleanupTestCase() { window_.reset(); }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::MainWindowTest)
#include "main_window_test.moc"
