// The view set (app/src/render/view_set.hpp) without Qt: offscreen windows and a host that is
// a plain queue, so each test says exactly which view rendered when. This executable links
// no Qt library, and bsr_render has no Qt include path: the view set cannot use Qt.
//
// What it checks: during a camera drag or a plane drag only BSR renders, at every step, and
// the VTK views render once the idle timer fires and at the release; the VTK views are built
// on another thread and only the newest build lands, the one it replaces freed; a hidden view
// does no work; the camera goes into the model at each render.
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkInteractorObserver.h>
#include <vtkPlaneWidget.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"
#include "model/scene_model.hpp"
#include "render/view_set.hpp"

namespace bsr::app {
namespace {

// Posted tasks and worker continuations run when the test drains them; the idle timer fires
// when the test says so.
class QueueHost : public ViewHost {
 public:
  ~QueueHost() override { join(); }
  void post(std::function<void()> task) override { posted_.push_back(std::move(task)); }
  void start_idle_timer(int ms, std::function<void()> fire) override {
    idle_ms_ = ms;
    idle_ = std::move(fire);
  }
  void stop_idle_timer() override {
    idle_ms_ = -1;
    idle_ = nullptr;
  }
  void run_on_worker(std::function<std::function<void()>()> work) override {
    workers_.emplace_back([this, work = std::move(work)] {
      std::function<void()> then = work();
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(then));
    });
  }
  void message(const std::string& text, int) override { messages.push_back(text); }
  void status_changed() override { ++status_changes; }
  bool shown() const override { return true; }

  // Runs what is posted, and what finished workers hand back, until nothing is left.
  void drain() {
    for (;;) {
      join();
      std::vector<std::function<void()>> done;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        done.swap(done_);
      }
      if (done.empty() && posted_.empty()) return;
      for (auto& then : done) then();
      while (!posted_.empty()) {
        std::function<void()> task = std::move(posted_.front());
        posted_.pop_front();
        task();
      }
    }
  }
  // The idle timer's wait is over.
  bool fire_idle() {
    if (!idle_) return false;
    std::function<void()> fire = std::move(idle_);
    stop_idle_timer();
    fire();
    return true;
  }
  int idle_ms() const { return idle_ms_; }

  std::vector<std::string> messages;
  int status_changes = 0;

 private:
  void join() {
    for (auto& t : workers_) t.join();
    workers_.clear();
  }
  std::deque<std::function<void()>> posted_;
  std::function<void()> idle_;
  int idle_ms_ = -1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::vector<std::function<void()>> done_;
};

// Counts a window's renders.
struct RenderCount {
  int n = 0;
  vtkSmartPointer<vtkCallbackCommand> command() {
    auto c = vtkSmartPointer<vtkCallbackCommand>::New();
    c->SetClientData(this);
    c->SetCallback(
        [](vtkObject*, unsigned long, void* self, void*) { ++static_cast<RenderCount*>(self)->n; });
    return c;
  }
};

struct Fixture {
  Fixture() {
    const std::int64_t dims[3] = {40, 44, 42};
    phantom::Scene scene = phantom::make_head_scene(dims, glm::dvec3(3.0));
    SceneOptions source;
    source.phantom = true;
    model = std::make_unique<SceneModel>(scene.volume, scene.substances, source, "phantom");
    auto bsr = std::make_shared<bsr::Renderer>(scene.volume, scene.substances);
    ViewSet::Windows windows;
    for (auto& w : windows) {
      w = vtk::new_offscreen_window("view_set_test");
      w->SetSize(160, 160);
      auto interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
      interactor->SetRenderWindow(w);
    }
    views = std::make_unique<ViewSet>(*model, bsr, windows, host, ViewSet::VtkViews{},
                                      BSR_RESOURCE_DIR);
    for (std::size_t i = 0; i < counts.size(); ++i) {
      windows[i]->AddObserver(vtkCommand::EndEvent, counts[i].command());
    }
  }
  // Both VTK views built and every view rendered once; the counts start from zero.
  void settle() {
    host.drain();
    ASSERT_TRUE(views->vtk_views_ready());
    views->render_all();
    host.drain();
    for (auto& c : counts) c.n = 0;
  }
  int renders(ViewId v) const { return counts[static_cast<std::size_t>(v)].n; }
  void interaction(unsigned long event) {
    views->render_window(ViewId::Bsr)->GetInteractor()->GetInteractorStyle()->InvokeEvent(event);
  }

  QueueHost host;
  std::unique_ptr<SceneModel> model;
  std::array<RenderCount, ViewSet::kViewCount> counts;
  std::unique_ptr<ViewSet> views;
};

// The plane widget's outline (white lines, vtkPlaneWidget's default) where the rectangle lies
// inside the head's section, so that the cut's cap lies under it: sampled along the middle
// three fifths of each edge (the corners carry the handles), a white pixel within 2 px of
// each sample, in every view.
TEST(ViewSet, ThePlanesOutlineShowsOverTheCutInEveryView) {
  constexpr int kSamplesPerEdge = 6;
  Fixture f;
  for (std::size_t i = 0; i < ViewSet::kViewCount; ++i) {
    f.views->render_window(static_cast<ViewId>(i))->GetInteractor()->Initialize();
  }
  f.settle();
  const PlaneRect whole = f.model->plane();
  const glm::dvec3 centre = 0.5 * (whole.point1 + whole.point2);
  const auto shrink = [&](const glm::dvec3& p) { return centre + 0.35 * (p - centre); };
  f.model->set_plane({shrink(whole.origin), shrink(whole.point1), shrink(whole.point2)}, false);
  // Off and on again: a vtkPlaneWidget that is disabled forgets its renderer.
  f.model->set_clip_enabled(false);
  f.model->set_clip_enabled(true);
  f.host.drain();
  f.views->render_all();
  f.host.drain();
  // Per view, how many samples of the outline have a white pixel near them.
  const auto outline_seen = [&](ViewId v) {
    const Frame frame = vtk::read_window(f.views->render_window(v));
    vtkPlaneWidget* widget = f.views->plane_widget(v);
    double o[3], p1[3], p2[3];
    widget->GetOrigin(o);
    widget->GetPoint1(p1);
    widget->GetPoint2(p2);
    const glm::dvec3 a(o[0], o[1], o[2]), b(p1[0], p1[1], p1[2]), c(p2[0], p2[1], p2[2]);
    const glm::dvec3 corners[4] = {a, b, b + c - a, c};
    vtkRenderer* renderer = f.views->view_renderer(v);
    const auto white_near = [&](const glm::dvec3& w) {
      renderer->SetWorldPoint(w.x, w.y, w.z, 1.0);
      renderer->WorldToDisplay();
      const double* d = renderer->GetDisplayPoint();
      const int x0 = static_cast<int>(std::lround(d[0]));
      const int y0 = frame.height - 1 - static_cast<int>(std::lround(d[1]));
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = x0 + dx, y = y0 + dy;
          if (x < 0 || y < 0 || x >= frame.width || y >= frame.height) continue;
          const std::uint8_t* px = &frame.rgba[4 * (static_cast<std::size_t>(y) * frame.width + x)];
          if (px[0] > 200 && px[1] > 200 && px[2] > 200) return true;
        }
      }
      return false;
    };
    int seen = 0;
    for (int e = 0; e < 4; ++e) {
      for (int k = 0; k < kSamplesPerEdge; ++k) {
        const double t = 0.2 + 0.6 * k / (kSamplesPerEdge - 1.0);
        seen += white_near(corners[e] + t * (corners[(e + 1) % 4] - corners[e])) ? 1 : 0;
      }
    }
    return seen;
  };
  constexpr int kSamples = 4 * kSamplesPerEdge;
  for (const ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) {
    ASSERT_TRUE(f.views->plane_widget(v)->GetEnabled());
    const int seen = outline_seen(v);
    std::printf("%s: the outline seen at %d of %d samples\n", to_string(v), seen, kSamples);
    EXPECT_EQ(seen, kSamples) << to_string(v);
  }
  // The white is the outline's: with the widgets off, the same samples see none.
  for (const ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) {
    f.views->plane_widget(v)->Off();
  }
  f.views->render_all();
  f.host.drain();
  for (const ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) {
    const int seen = outline_seen(v);
    std::printf("%s, widget off: white at %d of %d samples\n", to_string(v), seen, kSamples);
    EXPECT_EQ(seen, 0) << to_string(v);
  }
}

TEST(ViewSet, TheVtkViewsAreBuiltOnAnotherThreadAndAppearWhenReady) {
  Fixture f;
  // Before the builds land: the panes say so, and BSR renders alone.
  EXPECT_FALSE(f.views->vtk_views_ready());
  EXPECT_NE(f.views->caption(ViewId::Raycast).find("building"), std::string::npos);
  f.views->render_all();
  EXPECT_EQ(f.renders(ViewId::Bsr), 1);
  EXPECT_GT(f.views->bsr_frame().width, 0);
  f.host.drain();
  ASSERT_TRUE(f.views->vtk_views_ready());
  EXPECT_NE(f.views->last_rebuild_thread(), std::thread::id());
  EXPECT_NE(f.views->last_rebuild_thread(), std::this_thread::get_id());
  EXPECT_EQ(f.views->caption(ViewId::Raycast).find("building"), std::string::npos);
  EXPECT_TRUE(f.host.messages.empty()) << f.host.messages.front();
}

TEST(ViewSet, DuringACameraDragOnlyBsrRendersUntilItPausesOrEnds) {
  Fixture f;
  f.settle();
  f.interaction(vtkCommand::StartInteractionEvent);
  for (int step = 1; step <= 3; ++step) {
    f.views->camera()->Azimuth(4.0);
    f.host.drain();
    EXPECT_EQ(f.renders(ViewId::Bsr), step);
    EXPECT_EQ(f.renders(ViewId::Raycast), 0);
    EXPECT_EQ(f.renders(ViewId::Surface), 0);
    EXPECT_EQ(f.host.idle_ms(), 250);  // the VTK views wait for a pause
  }
  // The model has the camera BSR drew.
  double p[3];
  f.views->camera()->GetPosition(p);
  ASSERT_TRUE(f.model->camera().has_value());
  EXPECT_EQ(f.model->camera()->position, glm::dvec3(p[0], p[1], p[2]));
  // A pause: the VTK views catch up, BSR does not render again.
  ASSERT_TRUE(f.host.fire_idle());
  EXPECT_EQ(f.renders(ViewId::Raycast), 1);
  EXPECT_EQ(f.renders(ViewId::Surface), 1);
  EXPECT_EQ(f.renders(ViewId::Bsr), 3);
  // The release: every view renders.
  f.interaction(vtkCommand::EndInteractionEvent);
  f.host.drain();
  EXPECT_EQ(f.renders(ViewId::Bsr), 4);
  EXPECT_EQ(f.renders(ViewId::Raycast), 2);
  EXPECT_EQ(f.renders(ViewId::Surface), 2);
}

TEST(ViewSet, APlaneDragStepRecompositesBsrAloneAndTheReleaseRendersAll) {
  Fixture f;
  f.settle();
  const Stats before = f.views->bsr_renderer().stats();
  PlaneRect rect = f.model->plane();
  for (int step = 1; step <= 3; ++step) {
    rect.origin.y += 2.0;
    rect.point1.y += 2.0;
    rect.point2.y += 2.0;
    f.model->set_plane(rect, /*dragging=*/true);
    EXPECT_EQ(f.renders(ViewId::Bsr), step);  // at once, not posted
    f.host.drain();
    EXPECT_EQ(f.renders(ViewId::Bsr), step);
    EXPECT_EQ(f.renders(ViewId::Raycast), 0);
  }
  // A plane move is no new view: BSR's projection did not run again.
  const Stats after = f.views->bsr_renderer().stats();
  EXPECT_EQ(after.stages[static_cast<std::size_t>(Stage::Projection)].runs,
            before.stages[static_cast<std::size_t>(Stage::Projection)].runs);
  EXPECT_EQ(after.stages[static_cast<std::size_t>(Stage::Compositing)].runs,
            before.stages[static_cast<std::size_t>(Stage::Compositing)].runs + 3);
  f.model->set_plane(rect, /*dragging=*/false);
  f.host.drain();
  EXPECT_EQ(f.renders(ViewId::Raycast), 1);
  EXPECT_EQ(f.renders(ViewId::Surface), 1);
}

TEST(ViewSet, OnlyTheNewestRebuildLandsAndTheViewItReplacesIsFreed) {
  Fixture f;
  f.settle();
  const std::weak_ptr<const vtk::VtkView> first = f.views->vtk_view(ViewId::Surface);
  vtk::VtkViewOptions a = f.model->view_options(ViewId::Surface);
  a.smoothing_iterations = 5;
  vtk::VtkViewOptions b = a;
  b.smoothing_iterations = 9;
  f.model->set_view_options(ViewId::Surface, a);
  f.model->set_view_options(ViewId::Surface, b);
  EXPECT_TRUE(f.views->rebuilds_pending());
  EXPECT_NE(f.views->caption(ViewId::Surface).find("rebuilding"), std::string::npos);
  f.host.drain();
  EXPECT_FALSE(f.views->rebuilds_pending());
  EXPECT_EQ(f.views->vtk_options(ViewId::Surface).smoothing_iterations, 9);
  EXPECT_TRUE(first.expired());
  EXPECT_EQ(f.views->caption(ViewId::Surface).find("rebuilding"), std::string::npos);
}

// The world position (mm, LPS) of what BSR shows at a pixel (x right, y down), or nothing.
std::optional<glm::dvec3> hit(const Fixture& f, double fx, double fy) {
  const Frame& frame = f.views->bsr_frame();
  const int x = static_cast<int>(fx * frame.width), y = static_cast<int>(fy * frame.height);
  const std::int64_t voxel = frame.voxel[static_cast<std::size_t>(y) * frame.width + x];
  if (voxel < 0) return std::nullopt;
  const Volume& v = f.model->volume();
  const std::int64_t i = voxel % v.dims[0], j = (voxel / v.dims[0]) % v.dims[1],
                     k = voxel / (v.dims[0] * v.dims[1]);
  return v.index_to_world(glm::dvec3(i, j, k));
}

// Each standard view shows the side it names, nearest the camera at the centre, with the
// screen oriented as a radiologist expects: superior up and the patient's right on the
// viewer's left from the front; from above and below, anterior up.
TEST(ViewSet, EachStandardViewShowsItsSideTheRightWayUp) {
  Fixture f;
  f.settle();
  f.model->set_clip_enabled(false);  // the default plane cuts the front half away
  const glm::dvec3 c = f.model->volume().center_world();
  struct Expect {
    StandardView view;
    glm::dvec3 towards;   // where the centre pixel's surface lies from the centre
    glm::dvec3 screen_x;  // world direction of the screen's +x (right)
    glm::dvec3 screen_up;
  };
  const Expect cases[] = {
      {StandardView::Anterior, {0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {StandardView::Posterior, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},
      {StandardView::Left, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
      {StandardView::Right, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},
      // From above with anterior up, the patient's right is on the viewer's right.
      {StandardView::Superior, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}},
      {StandardView::Inferior, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}},
  };
  for (const Expect& e : cases) {
    SCOPED_TRACE(to_string(e.view));
    f.model->set_camera(f.model->standard_camera(e.view));
    f.host.drain();
    const auto centre = hit(f, 0.5, 0.5);
    ASSERT_TRUE(centre.has_value());
    EXPECT_GT(glm::dot(*centre - c, e.towards), 0.0);
    // Left of centre against right of it, above against below (y down in the frame).
    const auto left = hit(f, 0.4, 0.5), right = hit(f, 0.6, 0.5);
    const auto above = hit(f, 0.5, 0.4), below = hit(f, 0.5, 0.6);
    ASSERT_TRUE(left && right && above && below);
    EXPECT_GT(glm::dot(*right - *left, e.screen_x), 0.0);
    EXPECT_GT(glm::dot(*above - *below, e.screen_up), 0.0);
  }
}

TEST(ViewSet, AHiddenViewDoesNoWork) {
  Fixture f;
  f.settle();
  f.model->set_view_visible(ViewId::Raycast, false);
  f.host.drain();
  f.views->render_all();
  EXPECT_EQ(f.renders(ViewId::Raycast), 0);
  EXPECT_GE(f.renders(ViewId::Surface), 1);
  EXPECT_GE(f.renders(ViewId::Bsr), 1);
}

// What only the slices or the pointer show renders no view: the crosshair, the slices'
// window/level and label fill, the pointer's mode. A ruler is drawn in every view.
TEST(ViewSet, SliceStateRendersNoViewAndARulerRendersThem) {
  Fixture f;
  f.settle();
  f.model->set_crosshair(f.model->volume().center_world() + glm::dvec3(3.0));
  f.model->set_window_level({100.0, 50.0});
  f.model->set_slice_fill(0.5f);
  f.model->set_pointer_mode(PointerMode::Ruler);
  f.host.drain();
  for (ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) EXPECT_EQ(f.renders(v), 0);
  const glm::dvec3 c = f.model->volume().center_world();
  f.model->add_ruler({c, c + glm::dvec3(20.0, 0.0, 0.0)});
  f.host.drain();
  for (ViewId v : {ViewId::Bsr, ViewId::Raycast, ViewId::Surface}) EXPECT_EQ(f.renders(v), 1);
}

// In four-up only BSR of the three methods is on screen: the VTK views render nothing.
TEST(ViewSet, FourUpRendersTheVtkViewsNot) {
  Fixture f;
  f.settle();
  f.model->set_layout(Layout::FourUp);
  f.host.drain();
  f.views->render_all();
  EXPECT_EQ(f.renders(ViewId::Raycast), 0);
  EXPECT_EQ(f.renders(ViewId::Surface), 0);
  EXPECT_GE(f.renders(ViewId::Bsr), 1);
  f.model->set_layout(Layout::Comparison);
  f.host.drain();
  EXPECT_GE(f.renders(ViewId::Raycast), 1);
}

}  // namespace
}  // namespace bsr::app
