#pragma once
// What the stress suite's cases share (stress_command.cpp, stress_numeric_cases.cpp): the
// report of measured figures against their bounds, and the frame and rotation helpers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/frame.hpp"
#include "bsr/volume.hpp"
#include "bsr_phantom/phantom.hpp"

namespace bsr::app {

inline constexpr double kStressPi = 3.14159265358979323846;

// One measured figure against its bound.
struct StressRow {
  std::string name;  // case: check
  double measured = 0.0;
  std::string bound;   // as the bound is stated (README, "Stress")
  std::string result;  // PASS, FAIL, SKIP
};

class Report {
 public:
  void add(const std::string& name, double measured, const std::string& bound, bool pass) {
    rows_.push_back({name, measured, bound, pass ? "PASS" : "FAIL"});
    print(rows_.back());
  }
  // A figure that explains others, with no bound of its own.
  void info(const std::string& name, double measured, const std::string& what) {
    rows_.push_back({name, measured, what, "INFO"});
    print(rows_.back());
  }
  void skip(const std::string& name, const std::string& why) {
    rows_.push_back({name, std::nan(""), why, "SKIP"});
    print(rows_.back());
  }
  const std::vector<StressRow>& rows() const { return rows_; }
  bool failed() const {
    return std::any_of(rows_.begin(), rows_.end(),
                       [](const StressRow& r) { return r.result == "FAIL"; });
  }
  std::string csv() const {
    std::ostringstream os;
    os << "case,measured,bound,result\n";
    for (const StressRow& r : rows_) {
      os << '"' << r.name << "\"," << (std::isnan(r.measured) ? std::string() : fmt(r.measured))
         << ",\"" << r.bound << "\"," << r.result << "\n";
    }
    return os.str();
  }

 private:
  static std::string fmt(double x) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
  }
  static void print(const StressRow& r) {
    std::printf("%-4s  %-62s %12s  (%s)\n", r.result.c_str(), r.name.c_str(),
                std::isnan(r.measured) ? "-" : fmt(r.measured).c_str(), r.bound.c_str());
    std::fflush(stdout);
  }
  std::vector<StressRow> rows_;
};

// A rotation by `angle` radians about `axis` (random ones: validation/rotations.hpp).
glm::dmat3 axis_angle(glm::dvec3 axis, double angle);
// Luma of pixel i, and its RMSE between two frames.
double grey(const Frame& f, std::size_t i);
double grey_rmse(const Frame& a, const Frame& b);
// The same bits (depths equal, or both infinite).
bool frames_identical(const Frame& a, const Frame& b);
// No NaN and no -inf depth.
bool frame_finite(const Frame& f);
// Pixels any substance covers.
std::size_t covered(const Frame& f);
// The pixel size (mm) at which a `size`-pixel view fits the volume's bounding sphere.
double fit_pixel(const Volume& v, int size);
// The head phantom at these dimensions and spacing.
phantom::Scene head(const std::int64_t dims[3], const glm::dvec3& spacing);

// The suite's groups, each adding its rows to the report: cases 1 to 3 and the degenerate
// clips (stress_command.cpp), 4 to 7 (stress_numeric_cases.cpp). `bsr-bench stress` runs them
// all; the gtest suite tests/app/stress_test.cpp runs each as a test.
void rotation_drift(Report& rep, bool quick);
void anisotropy_and_zoom(Report& rep, bool quick);
void planar_floor(Report& rep, bool quick);
void degenerate_clips(Report& rep);
void determinism(Report& rep, bool quick);
void compositing_precision(Report& rep);
void extremes(Report& rep, bool quick);
void tracker_input(Report& rep);

}  // namespace bsr::app
