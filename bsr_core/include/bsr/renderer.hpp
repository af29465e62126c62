#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"
#include "bsr/frame.hpp"
#include "bsr/light.hpp"
#include "bsr/normal_codec.hpp"
#include "bsr/stats.hpp"
#include "bsr/substance.hpp"
#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr {

// How a projected voxel covers pixels (stage 3).
enum class Footprint : std::uint8_t {
  // The exact projection of the voxel box: the union of a substance's boxes is drawn with
  // its exact front depth. Provably hole-free; silhouettes follow the voxel staircase.
  Box,
  // The box, cut by the voxel's sub-voxel surface plane (its outward normal, placed by the
  // partial-volume fraction of its intensity): depth where the ray meets that plane, and
  // rim pixels the plane puts outside the surface dropped where the ray would leave the
  // substance anyway. Sub-voxel accurate silhouettes and depth.
  Surface,
};

const char* to_string(Footprint footprint);

struct RendererOptions {
  int threads = 0;  // 0: all the threading library offers
  NormalEncoding normal_encoding = NormalEncoding::Octahedral;
  // Sub-pixel phases per axis of the footprint table (stage 3). More phases fit the
  // voxel's projected silhouette more tightly: the overshoot is at most 1/(2 phases) px.
  int footprint_phases = 8;
  Footprint footprint = Footprint::Surface;
  // Surface footprint only: how far (pixels) coverage may reach past the estimated surface.
  // Holes inside the silhouette are stage 3's refill's to prevent, not the margin's; the
  // margin trades silhouette bias against depth error at grazing pixels. 0.1 px: sphere bias
  // 0.075 mm at 1/1/1 (0.116 at 0.25 px, 0.050 at 0), depth RMSE of Accuracy at 1/1/2.5
  // 0.587 voxel (0.562 at 0.25 px, 0.748 at 0), measured 2026-12-24.
  double surface_margin_px = 0.1;
  bool output_normals = false;  // fill Frame::normal (tests, bench)
};

// Buffered Surface Rendering. Owns the five cached stages; render() re-runs only those a
// change invalidated (docs/ARCHITECTURE.md, "Dirty stages") and counts and times each in stats().
class Renderer {
 public:
  Renderer(std::shared_ptr<const Volume> volume, std::vector<Substance> substances,
           RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  const Volume& volume() const;
  const std::vector<Substance>& substances() const;
  const View& view() const;
  const RendererOptions& options() const;

  // Each setter validates first and throws bsr::Error, leaving the renderer unchanged.
  void set_substance(std::size_t index, const Substance& substance);
  void set_view(const View& view);
  void set_light(const Light& light);
  void set_clip(std::optional<ClipPolygon> clip);
  void set_background(const glm::vec3& rgb);
  // Whether frames fill Frame::normal (RendererOptions::output_normals): only compositing runs
  // again. The bench times frames without them, as the viewer renders, and takes the normals
  // its error figures need from one frame more.
  void set_output_normals(bool on);

  // Runs the dirty stages and returns the frame; the reference stays valid until the next
  // render() or destruction.
  const Frame& render();

  const Stats& stats() const;
  void reset_stats();

  // These run stage 1 first if it has not run yet (so they are const in meaning, not in
  // effect: like render(), call them from one thread at a time).
  std::size_t surface_voxel_count(std::size_t substance) const;
  // World normal stored for a surface voxel of a substance (decoded, not flipped).
  glm::vec3 stored_normal(std::size_t substance, std::int64_t voxel) const;
  // Normalised intensity [0,1] of a voxel (the scale center/window apply to).
  float normalised_intensity(std::int64_t voxel) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsr
