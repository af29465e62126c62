#include "bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr/renderer.hpp"
#include "bsr/shading.hpp"
#include "bsr_io/scene_loader.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/side_by_side.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "pareto_plot.hpp"
#include "validation/statistics.hpp"
#include "validation/truth_errors.hpp"

namespace bsr::app {

namespace {

using validation::against_reference;
using validation::against_truth;
using validation::difference_image;
using validation::Errors;
using validation::percentile;
using validation::truth_image;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One CSV row: the columns the README's bench section lists, NaN where a figure does not apply.
struct Row {
  std::string dataset, method, variant;
  int width = 0, height = 0, threads = 0;
  std::string stage;
  double ms_median = kNaN, ms_p90 = kNaN;
  int runs = 0;
  double id_mismatch = kNaN, hole_px = kNaN, depth_mean_mm = kNaN, depth_p95_mm = kNaN;
  double normal_mean_deg = kNaN, normal_p95_deg = kNaN;
  double image_rmse = kNaN, psnr = kNaN, ssim = kNaN, cut_rmse = kNaN;
};

std::string cell(double x) {
  if (std::isnan(x)) return "";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string csv(const std::vector<Row>& rows) {
  std::ostringstream os;
  os << "dataset,method,variant,width,height,threads,stage,ms_median,ms_p90,runs,id_mismatch,"
        "hole_px,depth_mean_mm,depth_p95_mm,normal_mean_deg,normal_p95_deg,image_rmse,psnr,"
        "ssim,cut_rmse\n";
  for (const Row& r : rows) {
    os << r.dataset << ',' << r.method << ',' << r.variant << ',' << r.width << ',' << r.height
       << ',' << r.threads << ',' << r.stage << ',' << cell(r.ms_median) << ',' << cell(r.ms_p90)
       << ',' << r.runs << ',' << cell(r.id_mismatch) << ',' << cell(r.hole_px) << ','
       << cell(r.depth_mean_mm) << ',' << cell(r.depth_p95_mm) << ',' << cell(r.normal_mean_deg)
       << ',' << cell(r.normal_p95_deg) << ',' << cell(r.image_rmse) << ',' << cell(r.psnr) << ','
       << cell(r.ssim) << ',' << cell(r.cut_rmse) << "\n";
  }
  return os.str();
}

// A BSR variant's name in the rows: normal operator and footprint.
std::string bsr_variant(SurfaceCharacter op, Footprint fp) {
  return std::string(to_string(op)) + "_" + to_string(fp);
}
// The variant real data is measured against (agreement): ZH 3x3x3 normals, surface footprint.
std::string reference_variant() {
  return bsr_variant(SurfaceCharacter::Normal, Footprint::Surface);
}

// Times `step` after one warm-up: median and 90th percentile of `runs` repetitions.
void timed(Row& r, int runs, const std::function<void()>& step) {
  step();  // warm-up
  std::vector<double> ms;
  for (int k = 0; k < runs; ++k) {
    const auto t0 = Clock::now();
    step();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  r.ms_median = percentile(ms, 0.5);
  r.ms_p90 = percentile(ms, 0.9);
  r.runs = runs;
}

struct Dataset {
  std::string name;
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  std::optional<phantom::Phantom> truth;  // the phantom's analytic answer; none for files
  double load_ms = 0.0;
};

// The views every method renders: the same camera, the same clip polygon.
struct Scene {
  View view;
  View turned;  // a new view: the camera turned by 2 degrees
  ClipPolygon clip;
  ClipPolygon clip_moved;
};

Scene scene_for(const Volume& v, int size) {
  Scene s;
  s.view = View::anterior(size, size, 2.0 * v.bounding_radius_mm() / size).orbited(30, 20);
  s.turned = s.view.orbited(2, 0);
  const glm::dvec3 c = v.center_world() + glm::dvec3(0, 0.25 * v.spacing.y, 0);
  const double r = v.bounding_radius_mm();
  s.clip = ClipPolygon::from_plane_widget(c + glm::dvec3(-r, 0, -r), c + glm::dvec3(r, 0, -r),
                                          c + glm::dvec3(-r, 0, r));
  const glm::dvec3 d(0, 1.0, 0);
  s.clip_moved = ClipPolygon::from_plane_widget(
      c + d + glm::dvec3(-r, 0, -r), c + d + glm::dvec3(r, 0, -r), c + d + glm::dvec3(-r, 0, r));
  return s;
}

void put(Row& r, const Errors& e) {
  r.id_mismatch = e.id_mismatch;
  r.hole_px = e.hole_px;
  r.depth_mean_mm = e.depth_mean;
  r.depth_p95_mm = e.depth_p95;
  r.normal_mean_deg = e.normal_mean;
  r.normal_p95_deg = e.normal_p95;
  r.image_rmse = e.rmse;
  r.psnr = e.psnr;
  r.ssim = e.ssim;
  r.cut_rmse = e.cut_rmse;
}

// A new view timed (the camera turned by 2 degrees and back, each a new view), then the
// frames the errors are measured on: the view itself, and cut by the clip polygon.
struct ViewFrames {
  Frame shaded, cut;
};
template <typename SetView, typename SetClip, typename SetNormals, typename Render>
ViewFrames time_new_view(Row& nv, int runs, const Scene& sc, SetView&& set_view, SetClip&& set_clip,
                         SetNormals&& set_normals, Render&& render) {
  nv.stage = "new_view";
  bool flip = false;
  timed(nv, runs, [&] {
    flip = !flip;
    set_view(flip ? sc.turned : sc.view);
    render();
  });
  set_view(sc.view);
  set_normals(true);  // the error figures' frames (a no-op for the VTK views)
  ViewFrames f;
  f.shaded = render();
  set_clip(std::optional<ClipPolygon>(sc.clip));
  f.cut = render();
  set_clip(std::optional<ClipPolygon>());
  set_normals(false);
  return f;
}

// The edit stages every method is timed on, each toggled between two states: an opacity
// change of the first substance, a clip move of 1 mm, a colour change. The clip ends unset.
template <typename SetSubstance, typename SetClip, typename Render>
void time_edits(std::vector<Row>& rows, const Row& base, int runs, const Scene& sc,
                const Substance& first, SetSubstance&& set_substance, SetClip&& set_clip,
                Render&& render) {
  // A substance edit toggled on and off, each run; the substance restored after.
  const auto toggled = [&](const char* stage, auto&& edit) {
    Row r = base;
    r.stage = stage;
    bool on = false;
    timed(r, runs, [&] {
      on = !on;
      Substance s = first;
      if (on) edit(s);
      set_substance(s);
      render();
    });
    set_substance(first);
    rows.push_back(r);
  };
  // Each edit changes the substance whatever it was (a no-op would time nothing).
  toggled("recomposite_opacity", [](Substance& s) { s.opacity = s.opacity == 0.5f ? 1.0f : 0.5f; });
  Row cm = base;
  cm.stage = "clip_move";
  bool moved = false;
  timed(cm, runs, [&] {
    moved = !moved;
    set_clip(std::optional<ClipPolygon>(moved ? sc.clip_moved : sc.clip));
    render();
  });
  set_clip(std::optional<ClipPolygon>());
  rows.push_back(cm);
  toggled("colour_change", [](Substance& s) {
    const glm::vec3 red(1, 0, 0);
    s.colour = s.colour == red ? glm::vec3(0, 1, 0) : red;
  });
}

struct BenchOptions {
  bool phantom = false;
  std::vector<std::string> data;
  std::vector<std::string> intensity;
  bool quick = false;
  std::string out_dir;
  // A focused run: each, when given, replaces the plan's list.
  std::vector<int> sizes;
  std::vector<std::string> methods;  // of kMethods
  std::vector<int> threads;          // BSR's; the VTK mappers keep their own
};

// The methods a bench run can time, by their row names.
constexpr const char* kMethods[] = {"bsr", "raycast-cpu", "raycast-gpu", "surface"};

std::string method_list() {
  std::string out;
  for (const char* m : kMethods) out += std::string(out.empty() ? "" : ", ") + m;
  return out;
}

struct Plan {
  std::vector<glm::dvec3> spacings;
  std::vector<glm::dvec3> cortex_spacings;  // the gyrified cortex phantom's, noise-free
  std::vector<double> noises;
  std::vector<int> sizes;
  std::vector<int> threads;
  std::vector<SurfaceCharacter> operators;
  std::vector<Footprint> footprints;
  std::vector<double> samples;
  std::vector<bool> linear;
  std::vector<int> smoothing;
  std::vector<bool> marching_cubes;
  int runs = 5;
  int vtk_runs = 5;  // VTK's frames take 10-1000x BSR's here: fewer repeats keep the run short
  double grid_scale = 1.0;  // of the phantom's default 180x220x200 grid
  // Every VTK knob (sample distance x interpolation, both mappers; both surface algorithms
  // with and without smoothing) is swept at sweep_size on the sweep datasets; elsewhere, and
  // at every size, VTK runs its default variants (half-voxel steps, nearest; flying edges).
  int sweep_size = 256;
  std::vector<std::string> sweep_datasets;  // names; a --data file is always swept
  std::vector<std::string> methods;         // of kMethods
  bool runs_method(const std::string& m) const {
    return std::find(methods.begin(), methods.end(), m) != methods.end();
  }
};

// The options that chose the plan, as typed: the report's title.
std::string plan_options(const BenchOptions& o) {
  std::string out = o.quick ? "--quick" : "";
  const auto add = [&out](const char* flag, const std::string& list) {
    if (!list.empty()) out += std::string(out.empty() ? "" : " ") + flag + " " + list;
  };
  const auto join = [](const auto& items) {
    std::ostringstream os;
    for (std::size_t i = 0; i < items.size(); ++i) os << (i ? "," : "") << items[i];
    return os.str();
  };
  add("--sizes", join(o.sizes));
  add("--methods", join(o.methods));
  add("--threads", join(o.threads));
  return out;
}

// The plan with the focused options' lists in place of its own. The VTK knobs are swept at
// the first --sizes size when the plan's sweep size is not among them.
Plan focus(Plan p, const BenchOptions& o) {
  for (int size : o.sizes) {
    if (size < 16 || size > 4096) {
      throw Error("bench: --sizes " + std::to_string(size) + " is outside 16..4096");
    }
  }
  for (int t : o.threads) {
    if (t < 1 || t > 256)
      throw Error("bench: --threads " + std::to_string(t) + " is outside 1..256");
  }
  for (const std::string& m : o.methods) {
    if (std::find_if(std::begin(kMethods), std::end(kMethods),
                     [&](const char* k) { return m == k; }) == std::end(kMethods)) {
      throw Error("bench: method '" + m + "' is not one of " + method_list());
    }
  }
  if (!o.sizes.empty()) {
    p.sizes = o.sizes;
    if (std::find(p.sizes.begin(), p.sizes.end(), p.sweep_size) == p.sizes.end()) {
      p.sweep_size = p.sizes.front();
    }
  }
  if (!o.threads.empty()) p.threads = o.threads;
  if (!o.methods.empty()) p.methods = o.methods;
  return p;
}

Plan make_plan(bool quick) {
  Plan p;
  p.methods.assign(std::begin(kMethods), std::end(kMethods));
  if (quick) {
    p.spacings = {glm::dvec3(1, 1, 1), glm::dvec3(1, 1, 2.5)};
    p.cortex_spacings = {glm::dvec3(1, 1, 1)};
    p.noises = {0.0};
    p.sizes = {256};
    p.threads = {2};
    // The reference variant (ZH 3x3x3, surface footprint) first: on real data every other
    // variant is measured against its frames.
    p.operators = {SurfaceCharacter::Normal, SurfaceCharacter::Rough, SurfaceCharacter::Smooth};
    p.footprints = {Footprint::Surface, Footprint::Box};
    p.samples = {0.5, 1.0};
    p.linear = {false};
    p.smoothing = {0};
    p.marching_cubes = {false};
    p.runs = 3;
    p.vtk_runs = 3;
    p.grid_scale = 1.0;  // the bsr_core accuracy bounds are for the full grid
    p.sweep_size = 256;
    p.sweep_datasets = {"phantom_1_1_1_noise0", "phantom_1_1_2.5_noise0"};
  } else {
    p.spacings = {glm::dvec3(1, 1, 1), glm::dvec3(1, 1, 2.5), glm::dvec3(1, 1, 5)};
    p.cortex_spacings = {glm::dvec3(1, 1, 1), glm::dvec3(1, 1, 2.5)};
    p.noises = {0.0, 0.02};
    p.sizes = {256, 512, 1024};
    p.threads = {1, 2};
    // The reference variant (ZH 3x3x3, surface footprint) first: on real data every other
    // variant is measured against its frames.
    p.operators = {SurfaceCharacter::Normal, SurfaceCharacter::Rough, SurfaceCharacter::Smooth};
    p.footprints = {Footprint::Surface, Footprint::Box};
    p.samples = {0.25, 0.5, 1.0, 2.0};
    p.linear = {false, true};
    p.smoothing = {0, 20};
    p.marching_cubes = {false, true};
    p.runs = 5;
    p.vtk_runs = 3;
    p.sweep_size = 512;
    p.sweep_datasets = {"phantom_1_1_1_noise0", "phantom_1_1_5_noise2"};
  }
  return p;
}

std::string spacing_name(const glm::dvec3& s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g_%g_%g", s.x, s.y, s.z);
  return buf;
}

std::vector<Dataset> datasets(const BenchOptions& o, const Plan& plan) {
  std::vector<Dataset> out;
  if (o.phantom || o.data.empty()) {
    for (const glm::dvec3& sp : plan.spacings) {
      for (double noise : plan.noises) {
        const std::int64_t dims[3] = {
            std::llround(180 * plan.grid_scale), std::llround(220 * plan.grid_scale),
            std::max<std::int64_t>(8, std::llround(200 * plan.grid_scale / sp.z))};
        const glm::dvec3 spacing = sp / plan.grid_scale;
        phantom::RasterOptions ro;
        ro.noise_fraction = noise;
        const auto t0 = Clock::now();
        phantom::Scene s = phantom::make_head_scene(dims, spacing, ro);
        Dataset d;
        d.load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        char name[96];
        std::snprintf(name, sizeof name, "phantom_%s_noise%g", spacing_name(sp).c_str(),
                      noise * 100);
        d.name = name;
        d.volume = s.volume;
        d.substances = s.substances;
        d.truth = s.phantom;
        out.push_back(std::move(d));
      }
    }
    // The gyrified cortex: a folded ribbon where nearly every grey voxel is a surface voxel.
    for (const glm::dvec3& sp : plan.cortex_spacings) {
      const std::int64_t side = std::llround(160 * plan.grid_scale);
      const std::int64_t dims[3] = {
          side, side, std::max<std::int64_t>(8, std::llround(160 * plan.grid_scale / sp.z))};
      const auto t0 = Clock::now();
      phantom::Scene s = phantom::make_cortex_scene(dims, sp / plan.grid_scale);
      Dataset d;
      d.load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      d.name = "cortex_" + spacing_name(sp);
      d.volume = s.volume;
      d.substances = s.substances;
      d.truth = s.phantom;
      out.push_back(std::move(d));
    }
  }
  for (std::size_t i = 0; i < o.data.size(); ++i) {
    io::SceneFiles f;
    f.labels = o.data[i];
    if (i < o.intensity.size()) f.intensity = o.intensity[i];
    const auto t0 = Clock::now();
    io::LoadedScene s = io::load_scene(f);
    Dataset d;
    d.load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    d.name = fs::path(o.data[i]).filename().string();
    for (char& c : d.name) c = (c == ',' || c == ' ') ? '_' : c;
    d.volume = s.volume;
    d.substances = s.substances;
    out.push_back(std::move(d));
  }
  return out;
}

void write_images(const fs::path& dir, const std::string& stem, const Frame& frame,
                  const Frame& reference, const char* reference_name) {
  const Frame diff = difference_image(frame, reference);
  const Frame strip =
      vtk::side_by_side({&frame, &reference, &diff}, {stem, reference_name, "difference x4"});
  vtk::write_png(strip, (dir / (stem + ".png")).string());
}

int run_bench(const BenchOptions& o) {
  if (o.intensity.size() > o.data.size()) {
    throw Error("bench: more --intensity files than --data files");
  }
  const Plan plan = focus(make_plan(o.quick), o);
  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out / "images", ec);
  if (ec) throw Error(o.out_dir + ": cannot create the output folder: " + ec.message());
  std::vector<Row> rows;
  std::vector<std::string> swept;  // datasets where every VTK knob ran, in order
  std::vector<std::string> real;   // datasets with no truth (errors are agreement)
  const std::string csv_path = (out / "results.csv").string();
  const auto start = Clock::now();
  Light light;
  light.attenuation = false;  // the VTK views have no distance term: off for the comparison

  for (const Dataset& d : datasets(o, plan)) {
    std::printf(
        "bench: %s (%lldx%lldx%lld)\n", d.name.c_str(), static_cast<long long>(d.volume->dims[0]),
        static_cast<long long>(d.volume->dims[1]), static_cast<long long>(d.volume->dims[2]));
    std::fflush(stdout);
    Row load;
    load.dataset = d.name;
    load.method = "input";
    load.variant = d.truth ? "rasterise" : "read";
    load.stage = "load";
    load.ms_median = load.ms_p90 = d.load_ms;
    load.runs = 1;
    rows.push_back(load);
    // Every size's scene and truth first: each renderer is then built once and shown them all.
    struct SizedScene {
      int size;
      Scene sc;
      std::optional<phantom::Truth> truth, truth_cut;
    };
    std::vector<SizedScene> scenes;
    for (int size : plan.sizes) {
      SizedScene ss{size, scene_for(*d.volume, size), std::nullopt, std::nullopt};
      if (d.truth) {
        ss.truth = d.truth->trace(*d.volume, d.substances, ss.sc.view, light, std::nullopt);
        ss.truth_cut = d.truth->trace(*d.volume, d.substances, ss.sc.view, light, ss.sc.clip);
        write_images(out / "images", d.name + "_truth_" + std::to_string(size),
                     truth_image(*ss.truth), truth_image(*ss.truth), "truth");
      }
      scenes.push_back(std::move(ss));
    }
    std::map<int, Frame> reference;  // size -> BSR's shaded frame (ids in the same frame)
    // BSR, every operator, footprint and thread count, at every size.
    for (SurfaceCharacter op : plan.operators) {
      if (!plan.runs_method("bsr")) break;
      for (Footprint fp : plan.footprints) {
        for (int threads : plan.threads) {
          std::vector<Substance> subs = d.substances;
          for (auto& s : subs) s.character = op;
          RendererOptions ro;
          ro.footprint = fp;
          ro.threads = threads;
          // Timed as the viewer renders, without per-pixel normals; the error figures' frames
          // get them (time_new_view).
          ro.output_normals = false;
          const std::string variant = bsr_variant(op, fp);
          Row base;
          base.dataset = d.name;
          base.method = "bsr";
          base.variant = variant;
          base.threads = threads;
          Row surf = base;
          surf.stage = "surface_determination";
          std::unique_ptr<Renderer> r;
          timed(surf, std::max(1, plan.runs / 2), [&] {
            r = std::make_unique<Renderer>(d.volume, subs, ro);
            r->set_light(light);
            r->surface_voxel_count(0);
          });
          rows.push_back(surf);  // no output size: it does not depend on one
          for (const SizedScene& ss : scenes) {
            const Scene& sc = ss.sc;
            base.width = base.height = ss.size;
            Row nv = base;
            const auto [shaded, cut] = time_new_view(
                nv, plan.runs, sc, [&](const View& v) { r->set_view(v); },
                [&](const std::optional<ClipPolygon>& c) { r->set_clip(c); },
                [&](bool on) { r->set_output_normals(on); },
                [&]() -> const Frame& { return r->render(); });  // no copy inside the timing
            // Frames do not depend on the thread count, so the first is the reference's.
            const bool is_reference =
                variant == reference_variant() && threads == plan.threads.front();
            if (ss.truth) {
              put(nv, against_truth(shaded, shaded, true, *d.truth, *ss.truth, *ss.truth_cut, cut,
                                    *d.volume, subs));
            } else if (reference.count(ss.size) && !is_reference) {
              put(nv, against_reference(shaded, shaded, reference[ss.size], reference[ss.size]));
            }
            if (is_reference) {
              reference[ss.size] = shaded;
              write_images(out / "images", d.name + "_bsr_" + std::to_string(ss.size), shaded,
                           ss.truth ? truth_image(*ss.truth) : shaded,
                           ss.truth ? "truth" : "itself");
            }
            rows.push_back(nv);
            time_edits(
                rows, base, plan.runs, sc, subs[0],
                [&](const Substance& x) { r->set_substance(0, x); },
                [&](const std::optional<ClipPolygon>& c) { r->set_clip(c); }, [&] { r->render(); });
          }
        }
      }
    }
    // VTK: the two ray casts and the surfaces.
    struct VtkVariant {
      vtk::VtkViewOptions options;
      std::string method, variant;
      bool default_variant = false;
    };
    std::vector<VtkVariant> variants;
    for (auto m : {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu}) {
      for (double step : plan.samples) {
        for (bool lin : plan.linear) {
          VtkVariant v;
          v.options.method = m;
          v.options.sample_distance_voxels = step;
          v.options.linear_interpolation = lin;
          char name[64];
          std::snprintf(name, sizeof name, "step%g_%s", step, lin ? "linear" : "nearest");
          v.method = vtk::to_string(m);
          v.variant = name;
          v.default_variant = step == 0.5 && !lin;
          variants.push_back(v);
        }
      }
    }
    for (bool mc : plan.marching_cubes) {
      for (int smooth : plan.smoothing) {
        VtkVariant v;
        v.options.method = vtk::VtkMethod::Surface;
        v.options.marching_cubes = mc;
        v.options.smoothing_iterations = smooth;
        v.method = "surface";
        v.variant = std::string(mc ? "discrete_mc" : "discrete_fe") + (smooth ? "_smooth" : "");
        v.default_variant = !mc && smooth == 0;
        variants.push_back(v);
      }
    }
    const bool sweep = !d.truth || std::find(plan.sweep_datasets.begin(), plan.sweep_datasets.end(),
                                             d.name) != plan.sweep_datasets.end();
    if (sweep) swept.push_back(d.name);
    if (!d.truth) real.push_back(d.name);
    for (const VtkVariant& vv : variants) {
      if (!plan.runs_method(vv.method)) continue;
      std::vector<const SizedScene*> at;
      for (const SizedScene& ss : scenes) {
        if (vv.default_variant || (sweep && ss.size == plan.sweep_size)) at.push_back(&ss);
      }
      if (at.empty()) continue;
      Row base;
      base.dataset = d.name;
      base.method = vv.method;
      base.variant = vv.variant;
      base.threads = 0;  // VTK's own
      Row prep = base;
      prep.stage =
          vv.options.method == vtk::VtkMethod::Surface ? "surface_extraction" : "pipeline_setup";
      const auto t0 = Clock::now();
      auto view = std::make_unique<vtk::VtkView>(d.volume, d.substances, vv.options);
      prep.ms_median = prep.ms_p90 =
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      prep.runs = 1;
      rows.push_back(prep);
      vtk::VtkViewOptions id_options = vv.options;
      id_options.identity_colours = true;
      vtk::VtkView id_view(d.volume, d.substances, id_options);
      for (const SizedScene* ss : at) {
        const Scene& sc = ss->sc;
        base.width = base.height = ss->size;
        Row nv = base;
        const auto [shaded, cut] = time_new_view(
            nv, plan.vtk_runs, sc, [&](const View& v) { view->set_view(v); },
            [&](const std::optional<ClipPolygon>& c) { view->set_clip(c); }, [](bool) {},
            [&] { return view->render_offscreen(); });
        id_view.set_view(sc.view);
        const Frame ids = id_view.render_offscreen();
        if (ss->truth) {
          // Depth and normals as the view shows them, read back after the timings
          // (VtkView::render_geometry): the same geometric columns as BSR's.
          view->set_view(sc.view);
          const Frame geometry = view->render_geometry();
          Frame measured = shaded;
          measured.depth_mm = geometry.depth_mm;
          measured.normal = geometry.normal;
          put(nv, against_truth(measured, ids, true, *d.truth, *ss->truth, *ss->truth_cut, cut,
                                *d.volume, d.substances));
        } else if (reference.count(ss->size)) {
          put(nv, against_reference(shaded, ids, reference[ss->size], reference[ss->size]));
        }
        // One picture per method: the ray casts at half-voxel steps, nearest; flying edges.
        if (vv.default_variant) {
          write_images(out / "images", d.name + "_" + vv.method + "_" + std::to_string(ss->size),
                       shaded, ss->truth ? truth_image(*ss->truth) : reference[ss->size],
                       ss->truth ? "truth" : "BSR (reference)");
        }
        rows.push_back(nv);
        time_edits(
            rows, base, plan.vtk_runs, sc, d.substances[0],
            [&](const Substance& x) { view->set_substance(0, x); },
            [&](const std::optional<ClipPolygon>& c) { view->set_clip(c); },
            [&] { view->render_offscreen(); });
      }
      std::printf("bench:   %s %s (%.0f s so far)\n", vv.method.c_str(), vv.variant.c_str(),
                  std::chrono::duration<double>(Clock::now() - start).count());
      std::fflush(stdout);
    }
    // The rows so far, after each dataset: a long run that dies (VTK aborts the process when
    // it cannot make a GL context) keeps what it measured. The report is written at the end.
    write_file_atomically(csv_path, csv(rows));
  }

  // The plots and the report: new-view rows only, one point per variant.
  std::vector<ParetoPoint> points;
  for (const Row& r : rows) {
    if (r.stage != "new_view") continue;
    ParetoPoint p;
    p.dataset = r.dataset;
    p.size = r.width;
    p.label = r.method + " " + r.variant + " " + std::to_string(r.width) +
              (r.threads ? ", " + std::to_string(r.threads) + " threads" : "");
    p.group = r.method;
    p.ms = r.ms_median;
    p.image_rmse = r.image_rmse;
    p.normal_deg = r.normal_mean_deg;
    p.agreement = std::find(real.begin(), real.end(), r.dataset) != real.end();
    if (p.agreement && r.method == "bsr" && r.variant == reference_variant() &&
        r.threads == plan.threads.front()) {
      p.label += " (reference)";
    }
    points.push_back(p);
  }
  mark_fronts(points);
  // One plot per swept dataset, at the size where every knob was run.
  std::vector<std::pair<std::string, std::string>> plots;
  for (const std::string& name : swept) {
    const std::string file = plots.empty() ? "pareto.png" : "pareto_" + name + ".png";
    draw_pareto(points, name, plan.sweep_size, (out / file).string());
    plots.emplace_back(name, file);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  write_file_atomically(
      (out / "report.md").string(),
      bench_report(rows.size(), points, plan_options(o), describe_machine(), plots, seconds));
  std::printf("bench: %zu rows to %s, %zu plots, %s/report.md, %s/images/ in %.0f s\n", rows.size(),
              csv_path.c_str(), plots.size(), o.out_dir.c_str(), o.out_dir.c_str(), seconds);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Run time against error for every method, one process, one camera");
  cmd->add_flag("--phantom", opts->phantom, "The phantom datasets (default when no --data)");
  cmd->add_option("--data", opts->data, "A label map to add (repeatable)");
  cmd->add_option("--intensity", opts->intensity, "The intensity image of the --data before it");
  cmd->add_flag("--quick", opts->quick, "A small plan (under 2 minutes here)");
  cmd->add_option("--sizes", opts->sizes, "Output sides to run, e.g. 256,512 (replaces the plan's)")
      ->delimiter(',');
  cmd->add_option("--methods", opts->methods, "Methods to run, of " + method_list())
      ->delimiter(',');
  cmd->add_option("--threads", opts->threads, "BSR's thread counts, e.g. 1,2 (VTK keeps its own)")
      ->delimiter(',');
  cmd->add_option("--out-dir", opts->out_dir, "Folder for results.csv, pareto.png, report.md")
      ->required();
  cmd->callback([opts, &exit_code] { exit_code = run_bench(*opts); });
}

}  // namespace bsr::app
