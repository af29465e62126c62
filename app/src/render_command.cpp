#include "render_command.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "bsr/error.hpp"
#include "bsr/renderer.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "scene_options.hpp"
#include "vtk_options.hpp"

namespace bsr::app {

namespace {

struct RenderOptions {
  SceneOptions scene;
  VtkOptions vtk;
  std::string method = "bsr";
  std::string out;
  bool stats = false;
};

void print_stats(const Renderer& r, double wall_ms) {
  const Stats& s = r.stats();
  std::size_t voxels = 0;
  for (std::size_t i = 0; i < r.substances().size(); ++i) voxels += r.surface_voxel_count(i);
  std::printf(
      "surface voxels: %zu in %zu substances; projected %llu, back-facing %llu, "
      "off-screen %llu; skipped in splatting as hidden %llu\n",
      voxels, r.substances().size(), static_cast<unsigned long long>(s.voxels_projected),
      static_cast<unsigned long long>(s.voxels_back_facing),
      static_cast<unsigned long long>(s.voxels_off_screen),
      static_cast<unsigned long long>(s.voxels_occluded));
  std::printf("%-12s %6s %10s\n", "stage", "runs", "ms");
  for (std::size_t i = 0; i < kStageCount; ++i) {
    std::printf("%-12s %6llu %10.2f\n", to_string(static_cast<Stage>(i)),
                static_cast<unsigned long long>(s.stages[i].runs), s.stages[i].total_ms);
  }
  std::printf("%-12s %6s %10.2f\n", "total", "", wall_ms);
}

void run_render(const RenderOptions& o) {
  std::optional<vtk::VtkMethod> vtk_method;
  if (o.method != "bsr") vtk_method = vtk::parse_vtk_method(o.method);
  AppScene s = load_app_scene("render", o.scene);
  if (vtk_method) {
    vtk::VtkView view(s.volume, std::move(s.substances), make_vtk_options(*vtk_method, o.vtk));
    view.set_view(s.view);
    view.set_clip(s.clip);
    double frame_ms = 0.0;
    const Frame frame = view.render_offscreen(&frame_ms);
    vtk::write_png(frame, o.out);
    std::printf("wrote %s (%dx%d, %s)\n", o.out.c_str(), frame.width, frame.height,
                o.method.c_str());
    if (o.stats) {
      std::printf("%s loaded in %.1f ms; VTK preparation %.1f ms; first frame %.1f ms\n",
                  s.what.c_str(), s.load_ms, view.preparation_ms(), frame_ms);
    }
    return;
  }
  RendererOptions ropt;
  ropt.threads = o.scene.threads;
  Renderer renderer(s.volume, std::move(s.substances), ropt);
  renderer.set_view(s.view);
  renderer.set_clip(s.clip);
  const auto t1 = std::chrono::steady_clock::now();
  const Frame& frame = renderer.render();
  const auto t2 = std::chrono::steady_clock::now();
  vtk::write_png(frame, o.out);
  std::printf("wrote %s (%dx%d, BSR)\n", o.out.c_str(), frame.width, frame.height);
  if (o.stats) {
    const Volume& v = *s.volume;
    std::printf("%s %lldx%lldx%lld %s in %.1f ms\n", s.what.c_str(),
                static_cast<long long>(v.dims[0]), static_cast<long long>(v.dims[1]),
                static_cast<long long>(v.dims[2]), o.scene.phantom ? "rasterised" : "loaded",
                s.load_ms);
    print_stats(renderer, std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one view of one method to a PNG file");
  add_scene_options(cmd, opts->scene);
  cmd->add_option("--method", opts->method,
                  "bsr (no display needed), raycast-cpu, raycast-gpu or surface (under X or "
                  "xvfb-run)")
      ->capture_default_str();
  add_vtk_options(cmd, opts->vtk);
  cmd->add_flag("--stats", opts->stats, "Print the stage timings");
  cmd->add_option("--out", opts->out, "Output PNG")->required();
  cmd->callback([opts] { run_render(*opts); });
}

}  // namespace bsr::app
