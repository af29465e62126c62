#include "render_command.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bsr/error.hpp"
#include "bsr/phantom.hpp"
#include "bsr/renderer.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/scene_loader.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "cli_values.hpp"

namespace bsr::app {

namespace {

struct RenderOptions {
  bool phantom = false;
  std::vector<std::string> files;  // the label map (one)
  std::string intensity;
  std::string colours;
  std::vector<double> thresholds;
  std::string method = "bsr";
  std::string size = "512x512";
  std::string view = "0,0";
  double zoom = 1.0;
  std::string clip;
  std::string out;
  std::string phantom_dims = "180x220x200";
  std::string spacing = "1,1,1";
  double noise = 0.0;
  int threads = 0;
  bool stats = false;
  std::string blend = "labels";
  double sample_distance = 0.5;
  bool linear = false;
  int smoothing = 0;
  bool marching_cubes = false;
};

void print_stats(const Renderer& r, double wall_ms) {
  const Stats& s = r.stats();
  std::size_t voxels = 0;
  for (std::size_t i = 0; i < r.substances().size(); ++i) voxels += r.surface_voxel_count(i);
  std::printf(
      "surface voxels: %zu in %zu substances; projected %llu, back-facing %llu, "
      "off-screen %llu\n",
      voxels, r.substances().size(), static_cast<unsigned long long>(s.voxels_projected),
      static_cast<unsigned long long>(s.voxels_back_facing),
      static_cast<unsigned long long>(s.voxels_off_screen));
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
  if (o.phantom == !(o.files.empty() && o.intensity.empty())) {
    throw Error("render: give either --phantom or volume files (LABELS [--intensity FILE])");
  }
  if (o.files.size() > 1) throw Error("render: one label map at a time");
  if (!(o.zoom > 0.0) || o.zoom > 1000.0) {
    throw Error("render: --zoom " + std::to_string(o.zoom) + " must be in (0, 1000]");
  }
  const auto size = parse_size("--size", o.size);
  const auto angles = parse_view("--view", o.view);

  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  std::string what;
  if (o.phantom) {
    const auto dims = parse_dims("--phantom-dims", o.phantom_dims);
    const glm::dvec3 spacing = parse_vec3("--spacing", o.spacing);
    phantom::RasterOptions raster;
    raster.noise_fraction = o.noise;
    raster.threads = o.threads;
    phantom::Scene scene = phantom::make_head_scene(dims.data(), spacing, raster);
    volume = scene.volume;
    substances = std::move(scene.substances);
    what = "phantom";
  } else {
    vtk::SceneFiles files;
    if (!o.files.empty()) files.labels = o.files[0];
    files.intensity = o.intensity;
    files.colours = o.colours;
    files.thresholds = o.thresholds;
    vtk::LoadedScene scene = vtk::load_scene(files);
    volume = scene.volume;
    substances = std::move(scene.substances);
    what = files.labels.empty() ? files.intensity : files.labels;
    if (!scene.thresholds.empty()) {
      std::printf("substances by intensity threshold%s:", scene.thresholds.size() > 1 ? "s" : "");
      for (double t : scene.thresholds) std::printf(" %g", t);
      std::printf("%s\n", o.thresholds.empty() ? " (Otsu)" : "");
    }
  }

  // Fit the grid's bounding sphere to the shorter side at zoom 1.
  const double pixel_mm = 2.0 * volume->bounding_radius_mm() / std::min(size[0], size[1]) / o.zoom;
  const View view =
      View::anterior(size[0], size[1], pixel_mm).orbited(angles[0], angles[1], angles[2]);
  std::optional<ClipPolygon> clip;
  if (!o.clip.empty()) {
    const auto c = parse_clip("--clip", o.clip);
    clip = ClipPolygon::from_plane_widget(c[0], c[1], c[2]);
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (vtk_method) {
    vtk::VtkViewOptions vo;
    vo.method = *vtk_method;
    vo.blend = vtk::parse_blend(o.blend);
    vo.sample_distance_voxels = o.sample_distance;
    vo.linear_interpolation = o.linear;
    vo.smoothing_iterations = o.smoothing;
    vo.marching_cubes = o.marching_cubes;
    vtk::VtkView vtk_view(volume, std::move(substances), vo);
    vtk_view.set_view(view);
    vtk_view.set_clip(clip);
    double frame_ms = 0.0;
    const Frame frame = vtk_view.render_offscreen(&frame_ms);
    vtk::write_png(frame, o.out);
    std::printf("wrote %s (%dx%d, %s)\n", o.out.c_str(), frame.width, frame.height,
                o.method.c_str());
    if (o.stats) {
      std::printf("%s loaded in %.1f ms; VTK preparation %.1f ms; first frame %.1f ms\n",
                  what.c_str(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
                  vtk_view.preparation_ms(), frame_ms);
    }
    return;
  }
  RendererOptions ropt;
  ropt.threads = o.threads;
  Renderer renderer(volume, std::move(substances), ropt);
  renderer.set_view(view);
  renderer.set_clip(clip);
  const Frame& frame = renderer.render();
  const auto t2 = std::chrono::steady_clock::now();
  vtk::write_png(frame, o.out);
  std::printf("wrote %s (%dx%d, BSR)\n", o.out.c_str(), frame.width, frame.height);
  if (o.stats) {
    std::printf("%s %lldx%lldx%lld %s in %.1f ms\n", what.c_str(),
                static_cast<long long>(volume->dims[0]), static_cast<long long>(volume->dims[1]),
                static_cast<long long>(volume->dims[2]), o.phantom ? "rasterised" : "loaded",
                std::chrono::duration<double, std::milli>(t1 - t0).count());
    print_stats(renderer, std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one view of one method to a PNG file");
  cmd->add_flag("--phantom", opts->phantom, "Render the built-in analytic head phantom");
  cmd->add_option("labels", opts->files, "Label map (.nrrd, .seg.nrrd, .vtk, .vti, .mha, .nii)");
  cmd->add_option("--intensity", opts->intensity,
                  "Intensity image on the label map's grid, or alone (substances by threshold)");
  cmd->add_option("--colours", opts->colours, "ITK-SNAP or 3D Slicer colour table for the labels");
  cmd->add_option("--threshold", opts->thresholds,
                  "Intensity-only input: ascending thresholds, each starts a substance "
                  "(default: one, by Otsu's method)")
      ->delimiter(',');
  cmd->add_option("--method", opts->method,
                  "bsr (no display needed), raycast-cpu, raycast-gpu or surface (under X or "
                  "xvfb-run)")
      ->capture_default_str();
  cmd->add_option("--blend", opts->blend,
                  "Ray cast: labels (substance colours), or over the intensities composite, mip, "
                  "average")
      ->capture_default_str();
  cmd->add_option("--sample-distance", opts->sample_distance, "Ray cast step, voxels")
      ->capture_default_str();
  cmd->add_flag("--linear", opts->linear, "Ray cast: trilinear instead of nearest sampling");
  cmd->add_option("--smoothing", opts->smoothing,
                  "Surface: windowed-sinc smoothing iterations (0: off)")
      ->capture_default_str();
  cmd->add_flag("--marching-cubes", opts->marching_cubes,
                "Surface: discrete marching cubes instead of discrete flying edges");
  cmd->add_option("--size", opts->size, "Output WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--view", opts->view, "AZIMUTH,ELEVATION[,ROLL] degrees from anterior")
      ->capture_default_str();
  cmd->add_option("--zoom", opts->zoom, "Zoom; 1 fits the volume")->capture_default_str();
  cmd->add_option("--clip", opts->clip, "Clip polygon OX,OY,OZ:P1X,P1Y,P1Z:P2X,P2Y,P2Z (mm)");
  cmd->add_option("--phantom-dims", opts->phantom_dims, "Phantom grid NXxNYxNZ")
      ->capture_default_str();
  cmd->add_option("--spacing", opts->spacing, "Phantom voxel spacing X,Y,Z (mm)")
      ->capture_default_str();
  cmd->add_option("--noise", opts->noise, "Phantom noise, fraction of the intensity range");
  cmd->add_option("--threads", opts->threads, "Threads (0: all)")->capture_default_str();
  cmd->add_flag("--stats", opts->stats, "Print the stage timings");
  cmd->add_option("--out", opts->out, "Output PNG")->required();
  cmd->callback([opts] { run_render(*opts); });
}

}  // namespace bsr::app
