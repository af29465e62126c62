#include "vtk_options.hpp"

namespace bsr::app {

void add_vtk_options(CLI::App* cmd, VtkOptions& o) {
  cmd->add_option("--blend", o.blend,
                  "Ray cast: labels (substance colours), or over the intensities composite, mip, "
                  "average")
      ->capture_default_str();
  cmd->add_option("--sample-distance", o.sample_distance, "Ray cast step, voxels")
      ->capture_default_str();
  cmd->add_flag("--linear", o.linear, "Ray cast: trilinear instead of nearest sampling");
  cmd->add_option("--smoothing", o.smoothing,
                  "Surface: windowed-sinc smoothing iterations (0: off)")
      ->capture_default_str();
  cmd->add_flag("--marching-cubes", o.marching_cubes,
                "Surface: discrete marching cubes instead of discrete flying edges");
}

vtk::VtkViewOptions make_vtk_options(vtk::VtkMethod method, const VtkOptions& o) {
  vtk::VtkViewOptions v;
  v.method = method;
  v.blend = method == vtk::VtkMethod::Surface ? vtk::Blend::Labels : vtk::parse_blend(o.blend);
  v.sample_distance_voxels = o.sample_distance;
  v.linear_interpolation = o.linear;
  v.smoothing_iterations = o.smoothing;
  v.marching_cubes = o.marching_cubes;
  return v;
}

}  // namespace bsr::app
