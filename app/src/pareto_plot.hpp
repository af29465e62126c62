#pragma once
#include <string>
#include <vector>

namespace bsr::app {

// One method variant's new-view time against its errors, for the bench's plot and report.
struct ParetoPoint {
  std::string dataset;
  std::string label;        // method, variant, size, threads
  std::string group;        // method: one colour per method
  double ms = 0.0;          // median ms per new view
  double image_rmse = 0.0;  // NaN where not measured
  double normal_deg = 0.0;  // NaN where the method yields no normals
  bool front_rmse = false, front_normal = false;
};

// Marks the Pareto fronts (time and error both minimised) within each dataset.
void mark_fronts(std::vector<ParetoPoint>& points);

// Two charts side by side (VTK's charts: vtkChartXY, log-scale time axis): ms per new view
// against image RMSE, and against normal error, for the first dataset, one series per method,
// the fronts drawn as lines. Needs an X display (xvfb-run). Throws bsr::Error on failure.
void draw_pareto(std::vector<ParetoPoint>& points, const std::string& png_path);

// The report: per dataset the new-view table sorted by time with errors and front membership,
// and the ratios of BSR's fastest new view to each VTK method's fastest.
std::string bench_report(std::size_t rows, const std::vector<ParetoPoint>& points, bool quick);

}  // namespace bsr::app
