#include "scene_options.hpp"

#include <chrono>
#include <cstdio>
#include <utility>

#include "bsr/error.hpp"
#include "bsr_io/scene_loader.hpp"
#include "bsr_phantom/phantom.hpp"
#include "cli_values.hpp"

namespace bsr::app {

void add_scene_options(CLI::App* cmd, SceneOptions& o) {
  cmd->add_flag("--phantom", o.phantom, "Render the built-in analytic head phantom");
  cmd->add_option("labels", o.files, "Label map (.nrrd, .seg.nrrd, .vtk, .vti, .mha, .nii)");
  cmd->add_option("--intensity", o.intensity,
                  "Intensity image on the label map's grid, or alone (substances by threshold); "
                  "a folder is read as a DICOM series");
  cmd->add_option("--dicom-series", o.dicom_series,
                  "Which DICOM series of the --intensity folder (its SeriesInstanceUID), where "
                  "it holds several");
  cmd->add_option("--colours", o.colours, "ITK-SNAP or 3D Slicer colour table for the labels");
  cmd->add_option("--threshold", o.thresholds,
                  "Intensity-only input: ascending thresholds, each starts a substance "
                  "(default: one, by Otsu's method)")
      ->delimiter(',');
  cmd->add_option("--size", o.size, "Output WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--view", o.view, "AZIMUTH,ELEVATION[,ROLL] degrees from anterior")
      ->capture_default_str();
  cmd->add_option("--zoom", o.zoom, "Zoom; 1 fits the volume")->capture_default_str();
  cmd->add_option("--clip", o.clip, "Clip polygon OX,OY,OZ:P1X,P1Y,P1Z:P2X,P2Y,P2Z (mm)");
  cmd->add_option("--cut", o.cut,
                  "How far --clip cuts: whole-plane (every view, a half-space) or polygon (the "
                  "paper's tool: only inside the polygon's projection)")
      ->capture_default_str();
  cmd->add_option("--phantom-dims", o.phantom_dims, "Phantom grid NXxNYxNZ")->capture_default_str();
  cmd->add_option("--spacing", o.spacing, "Phantom voxel spacing X,Y,Z (mm)")
      ->capture_default_str();
  cmd->add_option("--noise", o.noise, "Phantom noise, fraction of the intensity range");
  cmd->add_option("--threads", o.threads, "Threads (0: all)")->capture_default_str();
}

AppScene load_app_scene(const std::string& command, const SceneOptions& o) {
  if (o.phantom == !(o.files.empty() && o.intensity.empty())) {
    throw Error(command + ": give either --phantom or volume files (LABELS [--intensity FILE])");
  }
  if (o.files.size() > 1) throw Error(command + ": one label map at a time");
  if (!(o.zoom > 0.0) || o.zoom > 1000.0) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%g", o.zoom);  // 1e300, not its 301 digits
    throw Error(command + ": --zoom " + shown + " must be in (0, 1000]");
  }
  const ClipExtent extent = parse_cut(command + ": --cut", o.cut);
  const auto size = parse_size("--size", o.size);
  const auto angles = parse_view("--view", o.view);
  AppScene s;
  const auto t0 = std::chrono::steady_clock::now();
  if (o.phantom) {
    const auto dims = parse_dims("--phantom-dims", o.phantom_dims);
    const glm::dvec3 spacing = parse_vec3("--spacing", o.spacing);
    phantom::RasterOptions raster;
    raster.noise_fraction = o.noise;
    raster.threads = o.threads;
    phantom::Scene scene = phantom::make_head_scene(dims.data(), spacing, raster);
    s.volume = scene.volume;
    s.substances = std::move(scene.substances);
    s.what = "phantom";
  } else {
    io::SceneFiles files;
    if (!o.files.empty()) files.labels = o.files[0];
    files.intensity = o.intensity;
    files.options.dicom_series = o.dicom_series;
    files.colours = o.colours;
    files.thresholds = o.thresholds;
    io::LoadedScene scene = io::load_scene(files);
    // The readers return their warnings; the application says them.
    for (const auto& w : scene.warnings)
      std::fprintf(stderr, "bsr-viewer: warning: %s\n", w.c_str());
    s.warnings = scene.warnings;  // the window shows them too
    s.volume = scene.volume;
    s.substances = std::move(scene.substances);
    s.what = files.labels.empty() ? files.intensity : files.labels;
    if (!scene.thresholds.empty()) {
      std::printf("substances by intensity threshold%s:", scene.thresholds.size() > 1 ? "s" : "");
      for (double t : scene.thresholds) std::printf(" %g", t);
      std::printf("%s\n", o.thresholds.empty() ? " (Otsu)" : "");
    }
  }
  s.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double pixel_mm =
      2.0 * s.volume->bounding_radius_mm() / std::min(size[0], size[1]) / o.zoom;
  s.view = View::anterior(size[0], size[1], pixel_mm).orbited(angles[0], angles[1], angles[2]);
  if (!o.clip.empty()) {
    const auto c = parse_clip("--clip", o.clip);
    s.clip = ClipPolygon::from_plane_widget(c[0], c[1], c[2]);
    s.clip->extent = extent;
  }
  return s;
}

}  // namespace bsr::app
