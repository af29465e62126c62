#include "compare_command.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "bsr/error.hpp"
#include "bsr/renderer.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/side_by_side.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "scene_options.hpp"
#include "vtk_options.hpp"

namespace bsr::app {

namespace {

struct CompareOptions {
  SceneOptions scene;
  VtkOptions vtk;
  std::string raycast = "raycast-cpu";
  std::string out;
};

using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Each view's first frame (with whatever preparation it needs) and a new view: the same
// camera turned by one degree, the figure that counts while a user rotates.
struct Timing {
  double first_ms = 0.0;
  double new_view_ms = 0.0;
};

std::string caption(const std::string& name, const Timing& t) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s\nnew view %.1f ms\nfirst frame %.0f ms", name.c_str(),
                t.new_view_ms, t.first_ms);
  return buf;
}

void run_compare(const CompareOptions& o) {
  const vtk::VtkMethod raycast = vtk::parse_vtk_method(o.raycast);
  if (raycast == vtk::VtkMethod::Surface) {
    throw Error("compare: --raycast must be raycast-cpu or raycast-gpu");
  }
  AppScene s = load_app_scene("compare", o.scene);
  const View turned = s.view.orbited(1.0, 0.0);

  RendererOptions ropt;
  ropt.threads = o.scene.threads;
  Renderer bsr(s.volume, s.substances, ropt);
  bsr.set_clip(s.clip);
  Timing tb;
  bsr.set_view(turned);
  auto t0 = Clock::now();
  bsr.render();
  tb.first_ms = ms(t0, Clock::now());
  bsr.set_view(s.view);
  t0 = Clock::now();
  const Frame bsr_frame = bsr.render();
  tb.new_view_ms = ms(t0, Clock::now());

  Frame frames[2];
  Timing tv[2];
  std::string notes[2];  // where a view cuts otherwise than BSR, as the window's captions say
  const vtk::VtkMethod methods[2] = {raycast, vtk::VtkMethod::Surface};
  for (int i = 0; i < 2; ++i) {
    t0 = Clock::now();
    vtk::VtkView view(s.volume, s.substances, make_vtk_options(methods[i], o.vtk));
    view.set_clip(s.clip);
    view.set_view(turned);
    view.render_offscreen();
    tv[i].first_ms = ms(t0, Clock::now());
    view.set_view(s.view);
    frames[i] = view.render_offscreen(&tv[i].new_view_ms);
    notes[i] = view.notes();
  }
  // The surfaces as they were made: which contouring, how much smoothing.
  const vtk::VtkViewOptions so = make_vtk_options(vtk::VtkMethod::Surface, o.vtk);
  const std::string surface =
      std::string("surface (") + (so.marching_cubes ? "discrete MC" : "discrete FE") +
      (so.smoothing_iterations > 0 ? ", smoothed " + std::to_string(so.smoothing_iterations)
                                   : std::string()) +
      ")";
  const std::string names[3] = {"BSR", vtk::to_string(methods[0]) + notes[0], surface + notes[1]};
  const Frame strip = vtk::side_by_side(
      {&bsr_frame, &frames[0], &frames[1]},
      {caption(names[0], tb), caption(names[1], tv[0]), caption(names[2], tv[1])});
  vtk::write_png(strip, o.out);
  std::printf("wrote %s (%s, %dx%d per view)\n", o.out.c_str(), s.what.c_str(), s.view.width,
              s.view.height);
  std::printf("%-36s %12s %14s\n", "view", "new view ms", "first frame ms");
  const Timing* all[3] = {&tb, &tv[0], &tv[1]};
  for (int i = 0; i < 3; ++i) {
    std::printf("%-36s %12.1f %14.1f\n", names[i].c_str(), all[i]->new_view_ms, all[i]->first_ms);
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "BSR beside VTK ray casting and surfaces on one camera, to one captioned PNG");
  add_scene_options(cmd, opts->scene);
  cmd->add_option("--raycast", opts->raycast, "raycast-cpu or raycast-gpu")->capture_default_str();
  add_vtk_options(cmd, opts->vtk);
  cmd->add_option("--out", opts->out, "Output PNG")->required();
  cmd->callback([opts] { run_compare(*opts); });
}

}  // namespace bsr::app
