// The window's two interactive figures (run under xvfb-run; one QApplication for the run):
//  - BM_FirstPicture: from the start of a load to BSR's first frame on screen, and to each VTK
//    view shown. The file is read and BSR's stage 1 runs as the controller runs them (on a
//    worker); the window then opens and the VTK views are built on workers behind BSR.
//    Counters: read_s (reading), bsr_s (read to BSR's frame shown), vtk_s (read to both
//    VTK views shown). The manual time is bsr_s.
//  - BM_CameraDrag: one step of a left-button rotate drag in the BSR view (512x512 on the
//    frog) with the ray cast and the surfaces visible beside it, as the interactor delivers it:
//    a mouse move, then the event loop's turn. Counters: fps (BSR frames a second),
//    vtk_renders (VTK frames during the drag: the views wait for its pause or release),
//    move_ms and loop_ms (the step's two parts) and bsr_ms (BSR's own stages, within the move).
#include <QVTKOpenGLStereoWidget.h>
#include <QApplication>
#include <QSurfaceFormat>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "bsr_phantom/phantom.hpp"
#include "gui/main_window.hpp"
#include "scene_options.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// 0: the built-in phantom (the window's default, 256^3 at 1 mm); 1: the frog; 2: a brain-sized
// volume, the gyrified cortex phantom (bsr_phantom/phantom.hpp: a folded grey-matter ribbon over
// white matter, nearly every ribbon voxel a surface voxel) on a 142x178x142 grid at 1 mm with a
// partial-volume intensity standing in for the T1, the size of a segmented MR head.
constexpr int kBrainSized = 2;
bsr::app::SceneOptions scene_options(int which) {
  bsr::app::SceneOptions o;
  if (which == 0) {
    o.phantom = true;
  } else {
    o.files = {(std::filesystem::path(BSR_SHARED_DATA_DIR) / "frog" / "frog.seg.nrrd").string()};
  }
  return o;
}

bool available(int which, benchmark::State& state) {
  if (which != 1 || std::filesystem::exists(scene_options(which).files[0])) return true;
  state.SkipWithError("no frog.seg.nrrd in BSR_SHARED_DATA_DIR");
  return false;
}

bsr::gui::SceneInput load(int which) {
  if (which == kBrainSized) {
    const std::int64_t dims[3] = {142, 178, 142};
    bsr::phantom::Scene scene = bsr::phantom::make_cortex_scene(dims, glm::dvec3(1.0));
    bsr::gui::SceneInput input;
    input.volume = scene.volume;
    input.substances = std::move(scene.substances);
    input.title = "cortex phantom 142x178x142";
    input.source.phantom = true;
    return input;
  }
  bsr::app::AppScene loaded = bsr::app::load_app_scene("bsr_gui_bench", scene_options(which));
  bsr::gui::SceneInput input;
  input.volume = loaded.volume;
  input.substances = std::move(loaded.substances);
  input.title = loaded.what;
  input.source = scene_options(which);
  return input;
}

void BM_FirstPicture(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!available(which, state)) return;
  double read_s = 0, bsr_s = 0, vtk_s = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    bsr::gui::SceneInput input = load(which);
    const auto t_read = Clock::now();
    bsr::gui::prepare(input);  // BSR's stage 1, on the loading worker in the viewer
    bsr::gui::MainWindow window(std::move(input));
    window.set_unsaved_prompt([] { return bsr::gui::MainWindow::UnsavedAnswer::Discard; });
    window.resize(1500, 900);
    // BSR's frame is on screen when its window ends the first render that drew one: the
    // event loop's turn that drew it may go on to the other views' windows (each a native
    // window with its own first expose), so the time is taken in the window's EndEvent.
    struct FirstFrame {
      bsr::gui::MainWindow* window;
      std::optional<Clock::time_point> at;
    } first{&window, std::nullopt};
    auto drawn = vtkSmartPointer<vtkCallbackCommand>::New();
    drawn->SetClientData(&first);
    drawn->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
      auto* f = static_cast<FirstFrame*>(data);
      if (!f->at && f->window->bsr_frame().width > 0) f->at = Clock::now();
    });
    window.render_window(bsr::gui::MainWindow::kBsr)->AddObserver(vtkCommand::EndEvent, drawn);
    window.show();
    while (!first.at) {
      QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
      if (!first.at) window.render_all();
    }
    window.render_window(bsr::gui::MainWindow::kBsr)->RemoveObserver(drawn);
    const auto t_bsr = *first.at;
    window.wait_for_views();
    window.render_all();
    const auto t_vtk = Clock::now();
    state.SetIterationTime(seconds(t_read, t_bsr));
    read_s += seconds(t0, t_read);
    bsr_s += seconds(t_read, t_bsr);
    vtk_s += seconds(t_read, t_vtk);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["read_s"] = read_s / n;
  state.counters["bsr_s"] = bsr_s / n;
  state.counters["vtk_s"] = vtk_s / n;
}
BENCHMARK(BM_FirstPicture)
    ->ArgName("scene")
    ->Arg(0)
    ->Arg(1)
    ->Arg(kBrainSized)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// Makes the BSR view `w` x `h` pixels: the window is resized around it (the views share the
// window's width equally, so the window grows by the difference times the visible views).
// Returns false where the window manager would not give it that size.
bool size_bsr_view(bsr::gui::MainWindow& window, int w, int h, int visible_views) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    QCoreApplication::processEvents();
    const int* size = window.render_window(bsr::gui::MainWindow::kBsr)->GetSize();
    if (size[0] == w && size[1] == h) return true;
    window.resize(window.width() + (w - size[0]) * visible_views, window.height() + (h - size[1]));
  }
  const int* size = window.render_window(bsr::gui::MainWindow::kBsr)->GetSize();
  return size[0] == w && size[1] == h;
}

void BM_CameraDrag(benchmark::State& state) {
  if (!available(1, state)) return;
  const bool vtk_visible = state.range(0) != 0;
  bsr::gui::SceneInput input = load(1);
  bsr::gui::prepare(input);
  bsr::gui::MainWindow window(std::move(input));
  window.set_unsaved_prompt([] { return bsr::gui::MainWindow::UnsavedAnswer::Discard; });
  window.resize(1800, 900);
  window.show();
  window.wait_for_views();
  if (!vtk_visible) {
    window.set_view_visible(bsr::gui::MainWindow::kRaycast, false);
    window.set_view_visible(bsr::gui::MainWindow::kSurface, false);
  }
  if (!size_bsr_view(window, 512, 512, vtk_visible ? 3 : 1)) {
    state.SkipWithError(
        "the BSR view could not be made 512x512 (run under xvfb-run -s "
        "\"-screen 0 2560x1440x24\")");
    return;
  }
  window.render_all();
  const int* size = window.render_window(bsr::gui::MainWindow::kBsr)->GetSize();
  int vtk_renders = 0;
  auto count = vtkSmartPointer<vtkCallbackCommand>::New();
  count->SetClientData(&vtk_renders);
  count->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  for (int v : {bsr::gui::MainWindow::kRaycast, bsr::gui::MainWindow::kSurface}) {
    window.render_window(v)->AddObserver(vtkCommand::EndEvent, count);
  }
  vtkRenderWindowInteractor* i = window.render_window(bsr::gui::MainWindow::kBsr)->GetInteractor();
  const int cx = size[0] / 2, cy = size[1] / 2;
  i->SetEventInformation(cx, cy);
  i->InvokeEvent(vtkCommand::LeftButtonPressEvent);
  int step = 0;
  double move_s = 0, events_s = 0;
  const bsr::Stats stats0 = window.bsr_stats();
  for (auto _ : state) {
    const auto t0 = Clock::now();
    // To and fro over 40 pixels (a few degrees a step), as a hand does.
    ++step;
    const int dx = ((step / 20) % 2 == 0 ? 1 : -1) * 2;
    i->SetEventInformation(i->GetEventPosition()[0] + dx, cy);
    i->InvokeEvent(vtkCommand::MouseMoveEvent);
    const auto t1 = Clock::now();
    QCoreApplication::processEvents();
    const auto t2 = Clock::now();
    move_s += seconds(t0, t1);
    events_s += seconds(t1, t2);
    state.SetIterationTime(seconds(t0, t2));
  }
  i->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
  const auto frames = static_cast<double>(window.bsr_stats().frames - stats0.frames);
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["bsr_frames_per_step"] = frames / static_cast<double>(state.iterations());
  state.counters["vtk_renders"] = vtk_renders;
  // Where a step's time goes: the interactor's move (the style turns the camera and renders
  // the BSR window), and the event loop's turn after it.
  state.counters["move_ms"] = 1e3 * move_s / static_cast<double>(state.iterations());
  // Of the move, BSR's own stages (the renderer's stage times, all stages).
  double bsr_ms = 0.0;
  for (std::size_t k = 0; k < bsr::kStageCount; ++k) {
    bsr_ms += window.bsr_stats().stages[k].total_ms - stats0.stages[k].total_ms;
  }
  state.counters["bsr_ms"] = bsr_ms / static_cast<double>(state.iterations());
  state.counters["loop_ms"] = 1e3 * events_s / static_cast<double>(state.iterations());
  state.counters["width"] = size[0];
  state.counters["height"] = size[1];
  state.SetLabel(vtk_visible ? "frog, BSR 512x512, VTK views visible"
                             : "frog, BSR 512x512 alone (for comparison)");
}
BENCHMARK(BM_CameraDrag)
    ->ArgName("vtk_visible")
    ->Arg(1)
    ->Arg(0)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
