// The Renderer: validation, the dirty-stage model of docs/ARCHITECTURE.md, and stage timing.
#include "bsr/renderer.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

#include "bsr/error.hpp"
#include "internal/stages.hpp"

namespace bsr {

using detail::SubstanceBuffer;
using detail::SurfaceSet;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Projection records are produced and splatted in chunks of this many voxels: large enough
// to amortise scheduling, small enough to balance two to sixteen threads.
constexpr std::size_t kChunk = 16384;

constexpr std::size_t kShadeBlock = 16384;  // pixels per shading unit

}  // namespace

struct Renderer::Impl {
  struct PerSubstance {
    detail::ProjectionOutput projection;  // stage 2's records, reused from view to view
    detail::ProjectionResult extent;
    std::uint64_t occluded = 0;  // voxels the last splat skipped as hidden
    bool normals_valid = false;
    bool shading_dirty = true;
    std::uint64_t projected_view = 0;  // view_version the buffers belong to; 0: never
    std::uint64_t shaded = 0;          // counts the shading runs of its buffer
    // What its layer behind the cut was built for; built is false until the first.
    struct CutKey {
      std::uint64_t view = 0, clip = 0, open = 0, shaded = 0;
      bool operator==(const CutKey&) const = default;
    };
    CutKey behind_for;
    bool behind_built = false;
    bool behind_needed = false;         // for behind_for: the layer is in use
    std::uint64_t behind_splatted = 0;  // voxels its last build splatted again
  };

  std::shared_ptr<const Volume> volume;
  RendererOptions options;
  int threads = 1;
  std::vector<Substance> substances;
  std::vector<PerSubstance> state;
  std::vector<SurfaceSet> surfaces;  // stage 1 output, indexed like substances
  std::vector<SubstanceBuffer> buffers;
  std::vector<detail::BehindLayer> behind;          // stage 4b, indexed like substances
  std::vector<const SubstanceBuffer*> behind_used;  // this frame's, for compositing
  detail::CutOpen cut_open;
  std::uint64_t cut_open_clip = 0;     // clip_raster_serial it was found for
  std::uint64_t cut_open_version = 0;  // counts its updates
  std::vector<std::uint8_t> cut_open_signature, cut_open_signature_scratch;
  detail::CutNeed cut_need;  // scratch, one substance at a time
  // Scratch of each thread where the substances' layers are built in parallel.
  std::vector<detail::CutNeed> cut_need_per_thread;
  std::vector<detail::BehindCutScratch> behind_scratch_per_thread;
  detail::BehindCutScratch behind_scratch;
  std::vector<std::uint16_t> label_to_substance;
  float intensity_min = 0.0f;
  float intensity_scale = 1.0f;  // normalised = (I - intensity_min) * intensity_scale

  View view;
  std::uint64_t view_version = 1;
  detail::ViewTransform vt;
  std::uint64_t vt_version = 0;
  detail::FootprintTable footprint;
  Light light;
  std::optional<ClipPolygon> clip;
  detail::ClipRaster clip_raster;
  std::uint64_t clip_version = 1;
  std::uint64_t clip_raster_version = 0;  // (clip_version, view_version) it was built for
  std::uint64_t clip_raster_view = 0;
  std::uint64_t clip_raster_serial = 0;  // counts the rasterisations
  glm::vec3 background{0.0f};

  bool surfaces_done = false;
  detail::OccupiedBox occupied;  // where the substances' voxels lie, with the surfaces
  std::vector<double> plateaus;  // compute_normals' per-label interior means, once per volume
  bool composite_dirty = true;
  Frame frame;
  detail::CompositeKept composite_kept;  // what the last composite left in `frame`
  Stats stats;

  void run_surfaces();
  void run_view_stages();
  void run_behind_cut();
  void run_composite();
  detail::SplatOptions splat_options() const {
    detail::SplatOptions o;
    o.surface = options.footprint == Footprint::Surface;
    o.margin_px = options.surface_margin_px;
    return o;
  }
  void ensure_view_transform();
};

namespace {

// More threads than any machine has cores gain nothing, and libgomp crashed (SIGSEGV) making
// 100,000 of them for `bsr-viewer render --threads 100000` (2026-12-25).
constexpr int kMaxThreads = 1024;

int resolve_threads(int requested) {
  if (requested < 0 || requested > kMaxThreads) {
    throw Error("renderer: thread count " + std::to_string(requested) + " is not 0 (all) to " +
                std::to_string(kMaxThreads));
  }
  return requested == 0 ? std::max(1, omp_get_max_threads()) : requested;
}

}  // namespace

Renderer::Renderer(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
                   RendererOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!volume) throw Error("renderer: no volume");
  volume->validate();
  if (substances.empty()) throw Error("renderer: no substances");
  if (substances.size() >= detail::kNoSubstanceIndex) {
    throw Error("renderer: at most 65534 substances");
  }
  if (!(options.surface_margin_px >= 0.0 && options.surface_margin_px <= 2.0)) {
    throw Error("renderer: surface margin must be 0..2 pixels");
  }
  if (options.footprint_phases < 1 || options.footprint_phases > 64) {
    throw Error("renderer: footprint phases must be 1..64");
  }
  Impl& m = *impl_;
  m.threads = resolve_threads(options.threads);
  m.label_to_substance.assign(65536, detail::kNoSubstanceIndex);
  for (std::size_t i = 0; i < substances.size(); ++i) {
    substances[i].validate();
    auto& slot = m.label_to_substance[substances[i].label];
    if (slot != detail::kNoSubstanceIndex) {
      std::ostringstream os;
      os << "renderer: substances '" << substances[slot].name << "' and '" << substances[i].name
         << "' share label " << substances[i].label;
      throw Error(os.str());
    }
    slot = static_cast<std::uint16_t>(i);
  }
  if (volume->has_intensity()) {
    // Table 1's center and window live on [0, 1]: intensities are normalised by the range.
    const IntensityNormalisation n = volume->intensity_normalisation();
    m.intensity_min = n.min;
    m.intensity_scale = n.scale;
  }
  m.volume = std::move(volume);
  m.options = options;
  m.substances = std::move(substances);
  m.state.resize(m.substances.size());
  m.surfaces.resize(m.substances.size());
  m.buffers.resize(m.substances.size());
  m.behind.resize(m.substances.size());
  m.behind_used.assign(m.substances.size(), nullptr);
  const double pixel = std::min({m.volume->spacing.x, m.volume->spacing.y, m.volume->spacing.z});
  m.view = View::anterior(256, 256, pixel);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const Volume& Renderer::volume() const { return *impl_->volume; }
const std::vector<Substance>& Renderer::substances() const { return impl_->substances; }
const View& Renderer::view() const { return impl_->view; }
const RendererOptions& Renderer::options() const { return impl_->options; }
const Stats& Renderer::stats() const { return impl_->stats; }
void Renderer::reset_stats() { impl_->stats = Stats{}; }

void Renderer::set_substance(std::size_t index, const Substance& s) {
  Impl& m = *impl_;
  if (index >= m.substances.size()) {
    throw Error("renderer: substance index " + std::to_string(index) + " out of range");
  }
  s.validate();
  Substance& old = m.substances[index];
  if (s.label != old.label) {
    throw Error("renderer: substance '" + old.name + "' cannot change its label");
  }
  auto& st = m.state[index];
  if (s.character != old.character) st.normals_valid = false;  // stage 1, this substance
  if (s.ambient != old.ambient || s.diffuse != old.diffuse || s.specular != old.specular ||
      s.specular_exponent != old.specular_exponent) {
    st.shading_dirty = true;  // stage 4
  }
  // Everything else (colour, opacity, visibility, permeability, center/window) is stage 5;
  // a substance shown again projects at render() only if its buffers are of another view.
  old = s;
  m.composite_dirty = true;
}

void Renderer::set_view(const View& view) {
  view.validate();
  Impl& m = *impl_;
  View v = view;
  v.rotation = orthonormalize(view.rotation);
  const bool same = v.rotation == m.view.rotation && v.pixel_mm == m.view.pixel_mm &&
                    v.width == m.view.width && v.height == m.view.height &&
                    v.pan_px == m.view.pan_px;
  if (same) return;
  m.view = v;
  ++m.view_version;
  m.composite_dirty = true;
}

void Renderer::set_light(const Light& light) {
  light.validate();
  Impl& m = *impl_;
  m.light = light;
  for (auto& st : m.state) st.shading_dirty = true;
  m.composite_dirty = true;
}

void Renderer::set_clip(std::optional<ClipPolygon> clip) {
  if (clip) clip->validate();
  Impl& m = *impl_;
  m.clip = std::move(clip);
  ++m.clip_version;
  m.composite_dirty = true;
}

void Renderer::set_background(const glm::vec3& rgb) {
  for (int c = 0; c < 3; ++c) {
    if (!(rgb[c] >= 0.0f && rgb[c] <= 1.0f)) throw Error("renderer: background must be in [0, 1]");
  }
  impl_->background = rgb;
  impl_->composite_dirty = true;
}

void Renderer::set_output_normals(bool on) {
  if (impl_->options.output_normals == on) return;
  impl_->options.output_normals = on;
  impl_->composite_dirty = true;
}

void Renderer::Impl::ensure_view_transform() {
  if (vt_version == view_version) return;
  // The per-axis tables keep their memory from view to view (no allocation once warm).
  std::array<std::vector<glm::dvec3>, 3> terms = std::move(vt.axis_terms);
  vt = detail::ViewTransform::make(*volume, view);
  vt.fill_axis_terms(*volume, terms);
  footprint = detail::FootprintTable::build(vt, options.footprint_phases);
  vt_version = view_version;
}

void Renderer::Impl::run_surfaces() {
  if (!surfaces_done) {
    const auto t0 = Clock::now();
    occupied = detail::determine_surfaces(*volume, label_to_substance, surfaces, threads);
    surfaces_done = true;
    stats[Stage::Surfaces].last_ms += ms_since(t0);
  }
  std::vector<detail::NormalRequest> requests;
  for (std::size_t s = 0; s < substances.size(); ++s) {
    if (state[s].normals_valid) continue;
    requests.push_back({substances[s].label, substances[s].character, &surfaces[s]});
  }
  if (requests.empty()) return;
  const auto t0 = Clock::now();
  detail::compute_normals(*volume, requests.data(), requests.size(), options.normal_encoding,
                          options.footprint == Footprint::Surface, threads, plateaus);
  for (std::size_t s = 0; s < substances.size(); ++s) {
    if (state[s].normals_valid) continue;
    state[s].normals_valid = true;
    state[s].shading_dirty = true;
    // The Surface footprint's splat places depths on, and trims the rim by, each voxel's
    // normal and sub-voxel offset, so its buffers are stale too: without this, a frame after a
    // change of surface character differed from a fresh renderer's on 141 pixels of 128x128
    // (Normals.ACharacterChangeMatchesAFreshRenderer).
    if (options.footprint == Footprint::Surface) state[s].projected_view = 0;
    ++stats[Stage::Surfaces].runs;  // one run per substance whose normals were computed
  }
  stats[Stage::Surfaces].last_ms += ms_since(t0);
  composite_dirty = true;
}

// Stages 2, 3 and 4 of every substance to update in one parallel region of tasks: per
// substance its projection chunks, then its splat's bands, then its shading blocks (each
// stage waits only for the same substance's previous one, so a thread never idles while
// another substance has work, and a substance's records and buffers are used while they are
// in cache). The frame meets one barrier, at the region's end, not one per stage and
// substance: each barrier waits for any thread a busy machine's scheduler has parked. Every
// task is deterministic and writes its own records or pixels, so the bits do not depend on
// the thread count or on which thread ran what.
void Renderer::Impl::run_view_stages() {
  ensure_view_transform();
  struct Job {
    std::size_t substance;
    bool project;
  };
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < substances.size(); ++s) {
    if (!substances[s].visible) continue;  // invisible substances are never projected
    const bool project = state[s].projected_view != view_version;
    if (project || state[s].shading_dirty) jobs.push_back({s, project});
  }
  if (jobs.empty()) return;
  // Largest first, so that the dynamic schedule ends on small units.
  std::sort(jobs.begin(), jobs.end(), [this](const Job& a, const Job& b) {
    const std::size_t na = surfaces[a.substance].size(), nb = surfaces[b.substance].size();
    return na > nb || (na == nb && a.substance < b.substance);
  });
  // Per job, the CPU time of its projection, splatting and shading tasks, and the voxels its
  // splat skipped.
  std::vector<std::array<double, 3>> cpu(jobs.size(), {0.0, 0.0, 0.0});
  std::vector<std::uint64_t> occluded(jobs.size(), 0);
  const auto timed = [](double& into, auto&& work) {
    const auto t = Clock::now();
    work();
    const double ms = ms_since(t);
#pragma omp atomic
    into += ms;
  };
  const detail::SplatOptions splat = splat_options();
  // Unsplit, each substance is one task that runs its stages itself (the inner tasks are
  // undeferred): no thread then waits for another before the region's end, and the frame
  // takes as long as the largest substance's task. Split, a substance's chunks, bands and
  // blocks are tasks that any thread takes, at a cost of about a third more work: the
  // gyrified cortex (64 % and 36 % of its surface voxels) unsplit took 0.96-0.97x the split
  // frame's time quiet and 0.94x under two busy processes, so 0.64 = 0.965 x 1/2 x 1.33
  // (bsr_core/bench/ab.sh, BSR_AB_SCENE=cortex, two threads, OpenMP waiting passively,
  // 2026-12-25). So a frame splits when a thread would idle (fewer substances than threads)
  // or its largest substance holds more than 4/3 of a thread's share of the voxels. The
  // head with one substance 97.6 % of three visible (BSR_AB_SCENE=skin) took 1.59x as long
  // unsplit on a quiet machine (under two busy processes, split took 1.06x the unsplit time);
  // the 8-substance head (the largest 38 %) took 1.07x as long split, under load.
  std::size_t work = 0;
  for (const Job& j : jobs) work += surfaces[j.substance].size();
  const std::size_t largest = surfaces[jobs.front().substance].size();
  const bool split = jobs.size() < static_cast<std::size_t>(threads) ||
                     3 * static_cast<std::size_t>(threads) * largest > 4 * work;
  const int bands = split ? threads : 1;
  const auto wall0 = Clock::now();
#pragma omp parallel num_threads(threads)
#pragma omp single
  for (std::size_t j = 0; j < jobs.size(); ++j) {
#pragma omp task firstprivate(j)
    {
      const std::size_t s = jobs[j].substance;
      // Pointers, not references: a task's implicit firstprivate of a reference copies the
      // object it refers to.
      PerSubstance* const st = &state[s];
      SubstanceBuffer* const buffer = &buffers[s];
      if (jobs[j].project) {
        // Stage 2, a task per chunk of records.
        const std::size_t chunks = detail::project_begin(surfaces[s], kChunk, st->projection);
#pragma omp taskgroup
        for (std::size_t c = 0; c < chunks; ++c) {
#pragma omp task firstprivate(c) if (split)
          timed(cpu[j][0],
                [&] { detail::project_chunk(surfaces[s], vt, footprint, c, st->projection); });
        }
        st->extent = detail::project_finish(st->projection);
        // Stage 3, a task per band of buffer rows.
        const int rows = detail::splat_begin(st->extent, vt, footprint, *buffer, bands);
        const int nb = std::min(bands, rows);
        std::uint64_t* skipped = &occluded[j];
#pragma omp taskgroup
        for (int b = 0; b < nb; ++b) {
#pragma omp task firstprivate(b) if (split)
          timed(cpu[j][1], [&] {
            const std::uint64_t n =
                detail::splat_rows(surfaces[s], splat, st->projection, vt, footprint, *buffer,
                                   rows * b / nb, rows * (b + 1) / nb, b);
#pragma omp atomic
            *skipped += n;
          });
        }
        timed(cpu[j][1], [&] { detail::splat_finish(vt, *buffer); });
        st->occluded = *skipped;
        st->projected_view = view_version;
      }
      // Stage 4, a task per block of pixels.
      const std::size_t area = buffer->key.size();
#pragma omp taskgroup
      for (std::size_t p = 0; p < area; p += kShadeBlock) {
#pragma omp task firstprivate(p) if (split)
        timed(cpu[j][2], [&] {
          detail::shade_pixels(surfaces[s], substances[s], light, vt, *buffer, p,
                               std::min(area, p + kShadeBlock));
        });
      }
      st->shading_dirty = false;
      ++st->shaded;
    }
  }
  const double wall = ms_since(wall0);
  // Per stage, its share of the wall time: the stages of different substances overlap, so
  // each gets the fraction of the threads' time it took.
  double total[3] = {0, 0, 0};
  for (const auto& c : cpu) {
    for (int k = 0; k < 3; ++k) total[k] += c[static_cast<std::size_t>(k)];
  }
  const double cpu_total = total[0] + total[1] + total[2];
  const Stage stage_of[3] = {Stage::Projection, Stage::Splatting, Stage::Shading};
  for (int k = 0; k < 3; ++k) {
    stats[stage_of[k]].last_ms += cpu_total > 0.0 ? wall * total[k] / cpu_total : 0.0;
  }

  bool any_projection = false;
  for (const Job& j : jobs) {
    if (!j.project) continue;
    if (!any_projection)
      stats.voxels_projected = stats.voxels_back_facing = stats.voxels_off_screen =
          stats.voxels_occluded = 0;
    any_projection = true;
    ++stats[Stage::Projection].runs;
    ++stats[Stage::Splatting].runs;
    stats.voxels_projected += state[j.substance].extent.projected;
    stats.voxels_back_facing += state[j.substance].extent.back_facing;
    stats.voxels_off_screen += state[j.substance].extent.off_screen;
    stats.voxels_occluded += state[j.substance].occluded;
  }
  stats[Stage::Shading].runs += jobs.size();
  composite_dirty = true;
}

// Stage 4b for each visible permeable substance whose front the cut removed where the cut is
// open; rebuilt when the view, the clip raster, the open pixels or the substance's shading
// changed (docs/ARCHITECTURE.md, "Dirty stages").
void Renderer::Impl::run_behind_cut() {
  std::fill(behind_used.begin(), behind_used.end(), nullptr);
  if (!clip_raster.active) return;
  const auto t0 = Clock::now();
  // The open pixels depend on the clip raster and on which substances' cuts saturate.
  std::vector<std::uint8_t>& signature = cut_open_signature_scratch;
  signature.resize(substances.size());
  for (std::size_t s = 0; s < substances.size(); ++s) {
    signature[s] = detail::cut_saturates(substances[s]) ? 1 : 0;
  }
  if (cut_open_clip != clip_raster_serial || signature != cut_open_signature) {
    detail::find_cut_open(*volume, clip_raster, substances, label_to_substance, cut_open, threads);
    cut_open_clip = clip_raster_serial;
    std::swap(cut_open_signature, signature);
    ++cut_open_version;
  }
  if (!cut_open.any) {
    stats[Stage::BehindCut].last_ms += ms_since(t0);
    return;
  }
  const detail::SplatOptions splat = splat_options();
  // The substances whose layer must be found again.
  std::vector<std::size_t> rebuild;
  for (std::size_t s = 0; s < substances.size(); ++s) {
    const Substance& sub = substances[s];
    PerSubstance& st = state[s];
    if (!sub.visible || !sub.permeable || sub.opacity <= 0.0f) continue;
    if (st.projected_view != view_version) continue;  // never projected for this view
    const PerSubstance::CutKey key{view_version, clip_raster_serial, cut_open_version, st.shaded};
    if (!st.behind_built || !(st.behind_for == key)) rebuild.push_back(s);
  }
  // Most projected voxels first, so that the dynamic schedule below ends on small units: the
  // frog's skin holds 44 % of its surface voxels, and taken in substance order it started
  // after the others had been shared out.
  std::sort(rebuild.begin(), rebuild.end(), [this](std::size_t a, std::size_t b) {
    const std::uint64_t na = state[a].extent.projected, nb = state[b].extent.projected;
    return na > nb || (na == nb && a < b);
  });
  // One substance's layer with `t` threads and its own scratch.
  const auto build = [&](std::size_t s, detail::CutNeed& need, detail::BehindCutScratch& scratch,
                         int t) {
    PerSubstance& st = state[s];
    detail::BehindCutInputs in;
    in.set = &surfaces[s];
    in.substance = &substances[s];
    in.light = &light;
    in.vt = &vt;
    in.splat = splat;
    in.projected = &st.projection.projected;
    in.chunk_counts = &st.projection.chunk_counts;
    in.runs = &st.projection.runs;
    in.chunk = kChunk;
    in.footprint = &footprint;
    in.clip = &clip_raster;
    in.open = &cut_open;
    in.front = &buffers[s];
    in.need = &need;
    in.scratch = &scratch;
    // Kept from the last clip move where the view and the substance's shading are those it
    // was built for (a change of either re-splats or reshades the front buffer).
    in.warm =
        st.behind_built && st.behind_for.view == view_version && st.behind_for.shaded == st.shaded;
    const detail::BehindCutResult built = detail::build_behind_cut(in, behind[s], t);
    st.behind_needed = built.needed;
    st.behind_splatted = built.splatted;
    st.behind_for = {view_version, clip_raster_serial, cut_open_version, st.shaded};
    st.behind_built = true;
  };
  // With enough substances to keep every thread busy (the frog's 25), each substance's layer
  // is one piece of a single parallel loop, run on one thread with that thread's scratch;
  // otherwise one substance at a time with every thread (each of its steps a parallel loop).
  // The layer's bits do not depend on the threads either way.
  if (threads > 1 && rebuild.size() >= 2 * static_cast<std::size_t>(threads)) {
    cut_need_per_thread.resize(static_cast<std::size_t>(threads));
    behind_scratch_per_thread.resize(static_cast<std::size_t>(threads));
    const auto n = static_cast<std::int64_t>(rebuild.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
    for (std::int64_t i = 0; i < n; ++i) {
      const auto me = static_cast<std::size_t>(omp_get_thread_num());
      build(rebuild[static_cast<std::size_t>(i)], cut_need_per_thread[me],
            behind_scratch_per_thread[me], 1);
    }
  } else {
    for (std::size_t s : rebuild) build(s, cut_need, behind_scratch, threads);
  }
  for (std::size_t s : rebuild) {
    stats[Stage::BehindCut].runs += state[s].behind_needed ? 1 : 0;
    stats.voxels_behind_cut += state[s].behind_splatted;
  }
  for (std::size_t s = 0; s < substances.size(); ++s) {
    const Substance& sub = substances[s];
    if (!sub.visible || !sub.permeable || sub.opacity <= 0.0f) continue;
    if (state[s].projected_view != view_version) continue;
    if (state[s].behind_needed) behind_used[s] = &behind[s].buffer;
  }
  stats[Stage::BehindCut].last_ms += ms_since(t0);
}

void Renderer::Impl::run_composite() {
  if (!clip) {
    clip_raster.active = false;  // its buffers kept for the next clip
  } else if (clip_raster_version != clip_version || clip_raster_view != view_version) {
    const auto t0 = Clock::now();
    detail::rasterise_clip(*volume, *clip, vt, occupied, clip_raster, threads);
    clip_raster_version = clip_version;
    clip_raster_view = view_version;
    ++clip_raster_serial;
    stats[Stage::Compositing].last_ms += ms_since(t0);
  }
  run_behind_cut();
  const auto t0 = Clock::now();
  detail::CompositeInputs in;
  in.volume = volume.get();
  in.substances = &substances;
  in.surfaces = &surfaces;
  in.buffers = &buffers;
  in.behind = &behind_used;
  in.label_to_substance = &label_to_substance;
  in.intensity_min = intensity_min;
  in.intensity_scale = intensity_scale;
  in.clip = &clip_raster;
  in.clip_paint = clip ? &*clip : nullptr;
  in.vt = &vt;
  in.background = background;
  in.output_normals = options.output_normals;
  in.kept = &composite_kept;
  detail::composite(in, frame, threads);
  ++stats[Stage::Compositing].runs;
  stats[Stage::Compositing].last_ms += ms_since(t0);
  ++stats.frames;
  composite_dirty = false;
}

const Frame& Renderer::render() {
  Impl& m = *impl_;
  for (auto& s : m.stats.stages) s.last_ms = 0.0;
  m.run_surfaces();
  m.run_view_stages();
  if (m.composite_dirty || m.frame.width != m.view.width || m.frame.height != m.view.height) {
    m.run_composite();
  }
  for (auto& s : m.stats.stages) s.total_ms += s.last_ms;
  return m.frame;
}

std::size_t Renderer::surface_voxel_count(std::size_t substance) const {
  Impl& m = *impl_;
  if (substance >= m.substances.size()) throw Error("renderer: substance index out of range");
  m.run_surfaces();
  return m.surfaces[substance].size();
}

glm::vec3 Renderer::stored_normal(std::size_t substance, std::int64_t voxel) const {
  Impl& m = *impl_;
  if (substance >= m.substances.size()) throw Error("renderer: substance index out of range");
  m.run_surfaces();
  const SurfaceSet& set = m.surfaces[substance];
  const std::int64_t nx = m.volume->dims[0], ny = m.volume->dims[1];
  const auto x = static_cast<std::uint16_t>(voxel % nx);
  const auto y = static_cast<std::uint16_t>((voxel / nx) % ny);
  const auto z = static_cast<std::uint16_t>(voxel / (nx * ny));
  // The list is sorted by linear index: binary search on (z, y, x).
  std::size_t lo = 0, hi = set.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    const auto key = std::make_tuple(set.pos[mid].z, set.pos[mid].y, set.pos[mid].x);
    if (key < std::make_tuple(z, y, x)) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo >= set.size() || set.pos[lo].x != x || set.pos[lo].y != y || set.pos[lo].z != z) {
    throw Error("renderer: voxel " + std::to_string(voxel) + " is not a surface voxel of '" +
                m.substances[substance].name + "'");
  }
  return decode_normal(set.normal[lo], m.options.normal_encoding);
}

float Renderer::normalised_intensity(std::int64_t voxel) const {
  const Impl& m = *impl_;
  if (!m.volume->has_intensity()) throw Error("renderer: the volume has no intensities");
  if (voxel < 0 || voxel >= m.volume->voxel_count()) throw Error("renderer: voxel out of range");
  return (m.volume->intensity[static_cast<std::size_t>(voxel)] - m.intensity_min) *
         m.intensity_scale;
}

}  // namespace bsr

namespace bsr {

const char* to_string(Footprint footprint) {
  switch (footprint) {
    case Footprint::Box:
      return "box";
    case Footprint::Surface:
      return "surface";
  }
  return "unknown";
}

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::Surfaces:
      return "surfaces";
    case Stage::Projection:
      return "projection";
    case Stage::Splatting:
      return "splatting";
    case Stage::Shading:
      return "shading";
    case Stage::BehindCut:
      return "behind cut";
    case Stage::Compositing:
      return "compositing";
  }
  return "unknown";
}

}  // namespace bsr
