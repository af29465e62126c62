#include "pareto_plot.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "bsr/error.hpp"
#include "bsr/frame.hpp"
#include "bsr/threading.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"

namespace bsr::app {

namespace {

// Within one dataset and size: a point is on the front when no other is at least as fast and at
// least as accurate, and better in one.
template <typename Get>
void mark(std::vector<ParetoPoint>& pts, Get error, bool ParetoPoint::*flag) {
  for (auto& p : pts) {
    const double e = error(p);
    if (!std::isfinite(e) || !std::isfinite(p.ms)) continue;
    bool dominated = false;
    for (const auto& q : pts) {
      const double f = error(q);
      if (&q == &p || q.dataset != p.dataset || q.size != p.size || !std::isfinite(f)) continue;
      if (q.ms <= p.ms && f <= e && (q.ms < p.ms || f < e)) {
        dominated = true;
        break;
      }
    }
    p.*flag = !dominated;
  }
}

const double kColours[][3] = {{220, 60, 40}, {40, 120, 220}, {40, 170, 80}, {200, 140, 20}};

void add_chart(vtkContextScene* scene, const std::vector<ParetoPoint>& pts, bool normal, float x0,
               float x1, bool agreement) {
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  chart->SetAutoSize(false);
  chart->SetSize(vtkRectf(x0, 0.0f, x1 - x0, 600.0f));
  chart->SetShowLegend(true);
  chart->SetTitle(normal      ? "new view: time against normal error"
                  : agreement ? "new view: time against image RMSE (vs BSR's reference: agreement)"
                              : "new view: time against image RMSE (vs truth)");
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("ms per new view (log)");
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)
      ->SetTitle(normal ? "mean normal error, degrees" : "image RMSE, 8-bit levels");
  std::map<std::string, std::vector<const ParetoPoint*>> groups;
  std::vector<const ParetoPoint*> front;
  for (const auto& p : pts) {
    const double e = normal ? p.normal_deg : p.image_rmse;
    if (!std::isfinite(e) || !(p.ms > 0.0)) continue;
    groups[p.group].push_back(&p);
    if (normal ? p.front_normal : p.front_rmse) front.push_back(&p);
  }
  int colour = 0;
  for (const auto& [name, members] : groups) {
    auto table = vtkSmartPointer<vtkTable>::New();
    auto xs = vtkSmartPointer<vtkDoubleArray>::New();
    xs->SetName("ms");
    auto ys = vtkSmartPointer<vtkDoubleArray>::New();
    ys->SetName(name.c_str());
    for (const ParetoPoint* p : members) {
      xs->InsertNextValue(p->ms);
      ys->InsertNextValue(normal ? p->normal_deg : p->image_rmse);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    vtkPlot* plot = chart->AddPlot(vtkChart::POINTS);
    plot->SetInputData(table, 0, 1);
    const double* c = kColours[colour++ % 4];
    plot->SetColor(static_cast<unsigned char>(c[0]), static_cast<unsigned char>(c[1]),
                   static_cast<unsigned char>(c[2]), 255);
    vtkPlotPoints::SafeDownCast(plot)->SetMarkerSize(8.0f);
  }
  if (front.size() >= 2) {
    std::sort(front.begin(), front.end(),
              [](const ParetoPoint* a, const ParetoPoint* b) { return a->ms < b->ms; });
    auto table = vtkSmartPointer<vtkTable>::New();
    auto xs = vtkSmartPointer<vtkDoubleArray>::New();
    xs->SetName("ms");
    auto ys = vtkSmartPointer<vtkDoubleArray>::New();
    ys->SetName("Pareto front");
    for (const ParetoPoint* p : front) {
      xs->InsertNextValue(p->ms);
      ys->InsertNextValue(normal ? p->normal_deg : p->image_rmse);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetColor(0, 0, 0, 255);
    line->SetWidth(1.5f);
  }
  scene->AddItem(chart);
}

}  // namespace

void mark_fronts(std::vector<ParetoPoint>& points) {
  mark(
      points, [](const ParetoPoint& p) { return p.image_rmse; }, &ParetoPoint::front_rmse);
  mark(
      points, [](const ParetoPoint& p) { return p.normal_deg; }, &ParetoPoint::front_normal);
}

void draw_pareto(const std::vector<ParetoPoint>& points, const std::string& dataset, int size,
                 const std::string& png_path) {
  vtk::hold_display("bench: the plot");
  std::vector<ParetoPoint> first;
  for (const auto& p : points) {
    if (p.dataset == dataset && p.size == size) first.push_back(p);
  }
  const bool agreement =
      std::any_of(first.begin(), first.end(), [](const ParetoPoint& p) { return p.agreement; });
  // Real data has no normal truth: no second chart to leave empty.
  const bool normals = std::any_of(
      first.begin(), first.end(), [](const ParetoPoint& p) { return std::isfinite(p.normal_deg); });
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(normals ? 1400 : 700, 600);
  add_chart(view->GetScene(), first, false, 0.0f, 700.0f, agreement);
  if (normals) add_chart(view->GetScene(), first, true, 700.0f, 1400.0f, agreement);
  // The charts lay their plots out during the first paint; the second draws them there.
  view->GetRenderWindow()->Render();
  view->GetRenderWindow()->Render();
  const Frame f = vtk::read_window(view->GetRenderWindow());
  vtk::write_png(f, png_path);
}

BenchMachine describe_machine() {
  BenchMachine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      m.cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);) {
    if (line.rfind("MemTotal:", 0) == 0) {
      const double kib = std::atof(line.substr(9).c_str());
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f GiB", kib / (1024.0 * 1024.0));
      m.memory = buf;
      break;
    }
  }
  m.threads = std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  m.openmp_wait = openmp_wait_policy();
  // The OpenGL the VTK views render with (llvmpipe where there is no GPU).
  auto window = vtk::new_offscreen_window("bench");
  window->SetSize(8, 8);
  window->Render();
  std::istringstream caps(window->ReportCapabilities());
  for (std::string line; std::getline(caps, line);) {
    if (line.find("OpenGL renderer string:") != std::string::npos) {
      m.opengl = line.substr(line.find(':') + 1);
      m.opengl.erase(0, m.opengl.find_first_not_of(' '));
    }
  }
  return m;
}

std::string bench_report(std::size_t rows, const std::vector<ParetoPoint>& points,
                         const std::string& plan_options, const BenchMachine& machine,
                         const std::vector<std::pair<std::string, std::string>>& plots,
                         double seconds) {
  std::ostringstream os;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  os << "# bsr-bench bench" << (plan_options.empty() ? "" : " (" + plan_options + ")") << "\n\n"
     << "Machine: " << machine.cpu << ", " << machine.threads << ", " << machine.memory
     << "; OpenGL: " << machine.opengl << "; OpenMP waits: " << machine.openmp_wait
     << ". The whole run took " << buf << ".\n\n"
     << rows << " rows in `results.csv` (every stage of every variant: load, surface "
     << "determination or extraction, new view, opacity, clip move, colour). Below: the "
     << "new-view figures, medians, per dataset and output size; errors against the "
     << "phantom's analytic truth, or for real data the agreement with BSR (ZH 3x3x3 normals, "
     << "surface footprint) labelled as such. Distance attenuation is off in BSR for the "
     << "comparison (the VTK views have none). A point is on the front when no variant at the "
     << "same size is both as fast and as accurate. The ratios compare the fastest variants of "
     << "each method at one size, measured in this one run.\n\n";
  for (const auto& [dataset, file] : plots) {
    os << "![" << dataset << "](" << file << ")\n\n";
  }
  std::vector<std::string> datasets;
  for (const auto& p : points) {
    if (std::find(datasets.begin(), datasets.end(), p.dataset) == datasets.end()) {
      datasets.push_back(p.dataset);
    }
  }
  for (const auto& d : datasets) {
    std::set<int> sizes;
    for (const auto& p : points) {
      if (p.dataset == d) sizes.insert(p.size);
    }
    os << "## " << d << "\n\n";
    for (const int size : sizes) {
      std::vector<const ParetoPoint*> pts;
      for (const auto& p : points) {
        if (p.dataset == d && p.size == size) pts.push_back(&p);
      }
      std::sort(pts.begin(), pts.end(),
                [](const ParetoPoint* a, const ParetoPoint* b) { return a->ms < b->ms; });
      const bool agreement =
          std::any_of(pts.begin(), pts.end(), [](const ParetoPoint* p) { return p->agreement; });
      os << "### " << size << " x " << size << "\n\n"
         << "| variant | ms per new view | "
         << (agreement ? "image RMSE against the reference (agreement, no truth)" : "image RMSE")
         << " | normal error, deg | on the front |\n|---|---|---|---|---|\n";
      std::map<std::string, double> fastest;
      for (const ParetoPoint* p : pts) {
        std::snprintf(
            buf, sizeof buf, "| %s | %.2f | %s | %s | %s |\n", p->label.c_str(), p->ms,
            std::isfinite(p->image_rmse) ? std::to_string(p->image_rmse).substr(0, 6).c_str() : "",
            std::isfinite(p->normal_deg) ? std::to_string(p->normal_deg).substr(0, 5).c_str() : "",
            p->front_rmse ? (p->front_normal ? "RMSE, normal" : "RMSE")
                          : (p->front_normal ? "normal" : ""));
        os << buf;
        auto [it, fresh] = fastest.emplace(p->group, p->ms);
        if (!fresh) it->second = std::min(it->second, p->ms);
      }
      if (fastest.count("bsr")) {
        os << "\nFastest new view at " << size << " x " << size << ", each VTK method against BSR:";
        for (const auto& [m, ms] : fastest) {
          if (m == "bsr") continue;
          std::snprintf(buf, sizeof buf, " %s %.2f ms, %.1fx BSR's %.2f ms;", m.c_str(), ms,
                        ms / fastest["bsr"], fastest["bsr"]);
          os << buf;
        }
        os << "\n\n";
      }
    }
  }
  return os.str();
}

}  // namespace bsr::app
