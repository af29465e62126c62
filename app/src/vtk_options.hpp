#pragma once
#include <string>

#include <CLI/CLI.hpp>

#include "bsr_vtk/vtk_view.hpp"

namespace bsr::app {

// The VTK comparison views' knobs, declared once for every subcommand that shows them.
struct VtkOptions {
  std::string blend = "labels";
  double sample_distance = 0.5;
  bool linear = false;
  int smoothing = 20;
  bool marching_cubes = false;
};

void add_vtk_options(CLI::App* cmd, VtkOptions& o);
vtk::VtkViewOptions make_vtk_options(vtk::VtkMethod method, const VtkOptions& o);

}  // namespace bsr::app
