#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bsr/clip_polygon.hpp"
#include "bsr/substance.hpp"
#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr::app {

// The options every rendering subcommand shares, declared once: what to load (the phantom or
// files) and how to look at it (size, orbit, zoom, clip polygon).
struct SceneOptions {
  bool phantom = false;
  std::vector<std::string> files;  // the label map (one)
  std::string intensity;           // a file, or a folder read as a DICOM series
  std::string dicom_series;        // which series of that folder (its SeriesInstanceUID)
  std::string colours;
  std::vector<double> thresholds;
  std::string phantom_dims = "180x220x200";
  std::string spacing = "1,1,1";
  double noise = 0.0;
  int threads = 0;
  std::string size = "512x512";
  std::string view = "0,0";
  double zoom = 1.0;
  std::string clip;
  std::string cut = "whole-plane";  // how far --clip cuts: "whole-plane" or "polygon"
};

void add_scene_options(CLI::App* cmd, SceneOptions& o);

struct AppScene {
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  std::string what;                   // "phantom" or the file
  double load_ms = 0.0;               // rasterising or reading
  std::vector<std::string> warnings;  // the readers' (also printed on stderr)
  View view;
  std::optional<ClipPolygon> clip;
};

// Validates the options, loads, and sets the view up: the volume's bounding sphere fits the
// shorter side at zoom 1, orbited from anterior as vtkCamera::Azimuth/Elevation/Roll do.
// Throws bsr::Error naming the option or file at fault.
AppScene load_app_scene(const std::string& command, const SceneOptions& o);

}  // namespace bsr::app
