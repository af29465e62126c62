#pragma once
#include <string>
#include <vector>

namespace bsr::app {

// One method variant's new-view time against its errors, for the bench's plot and report.
struct ParetoPoint {
  std::string dataset;
  std::string label;        // method, variant, size, threads
  int size = 0;             // output width = height, px
  std::string group;        // method: one colour per method
  double ms = 0.0;          // median ms per new view
  double image_rmse = 0.0;  // NaN where not measured
  double normal_deg = 0.0;  // NaN where the method yields no normals
  bool front_rmse = false, front_normal = false;
  // Real data: the errors are agreement with BSR's reference variant, not truth.
  bool agreement = false;
};

// Marks the Pareto fronts (time and error both minimised) within each dataset and output
// size (errors at different sizes are not one scale).
void mark_fronts(std::vector<ParetoPoint>& points);

// Two charts side by side (VTK's charts: vtkChartXY, log-scale time axis): ms per new view
// against image RMSE, and against normal error, for one dataset at one size, one series per
// method, the fronts drawn as lines. Needs an X display (xvfb-run). Throws bsr::Error on
// failure. mark_fronts must have run.
void draw_pareto(const std::vector<ParetoPoint>& points, const std::string& dataset, int size,
                 const std::string& png_path);

// What the report says about where it ran.
struct BenchMachine {
  std::string cpu, memory, opengl, threads;
  std::string openmp_wait;  // bsr::openmp_wait_policy()
};
BenchMachine describe_machine();

// The report: the machine; per dataset and size the new-view table sorted by time with errors
// and front membership, and the ratios of BSR's fastest new view to each VTK method's
// fastest at that size; `plan_options` are the options that chose the plan (empty for the
// full one); `plots` lists (dataset, png file name) of the plots drawn.
std::string bench_report(std::size_t rows, const std::vector<ParetoPoint>& points,
                         const std::string& plan_options, const BenchMachine& machine,
                         const std::vector<std::pair<std::string, std::string>>& plots,
                         double seconds);

}  // namespace bsr::app
