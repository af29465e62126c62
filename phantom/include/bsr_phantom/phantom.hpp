#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"
#include "bsr/light.hpp"
#include "bsr/substance.hpp"
#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr::phantom {

struct Ellipsoid {
  glm::dvec3 centre{0.0};
  glm::dvec3 radii{1.0};
  glm::dmat3 axes{1.0};  // columns: the world directions of the three radii

  // f(x) = |M (x - c)| with M = diag(1/r) axes^T: < 1 inside, 1 on the surface.
  double implicit(const glm::dvec3& x) const;
  glm::dvec3 implicit_gradient(const glm::dvec3& x) const;
  // Ray o + t d against the surface: entry and exit t, if it hits.
  bool intersect(const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1) const;
};

// Folds on an ellipsoid, as gyri and sulci: with l = M (x - c) the point in the ellipsoid's
// unit frame, e = |l| and u = l / e, the surface is F(x) = e (1 + a w(u)) = 1 with
//   w(u) = sin(k pi u_x) sin(k pi u_y) sin(k pi u_z)   (|w| <= 1),
// a star-shaped surface whose radius along u is 1 / (1 + a w(u)) of the ellipsoid's. No
// folds when the amplitude a is 0.
struct Fold {
  double amplitude = 0.0;  // a, in [0, 0.5]
  double frequency = 0.0;  // k: half-periods of w across the ellipsoid's unit diameter
};

// One painted region: later shapes overwrite earlier ones (painter's order), so a label is
// the last shape that contains the point.
struct Shape {
  std::string substance;
  std::uint16_t label = 0;
  Ellipsoid ellipsoid;
  Fold fold;
  float intensity = 0.0f;  // MR-like, arbitrary units 0..1000

  // F(x): < 1 inside, 1 on the surface (the ellipsoid's implicit() when unfolded).
  double implicit(const glm::dvec3& x) const;
  glm::dvec3 implicit_gradient(const glm::dvec3& x) const;
  // Every t (of either sign) where the line o + t d crosses the surface, in increasing
  // order, appended to `out`.
  void crossings(const glm::dvec3& o, const glm::dvec3& d, std::vector<double>& out) const;
  // Half the extent of the world box that holds the shape, per axis.
  glm::dvec3 half_extent() const;
};

struct RasterOptions {
  // Gaussian noise, as a fraction of the intensity range (0.02 = 2%).
  double noise_fraction = 0.0;
  // Partial-volume blur: a voxel straddling a boundary takes the fraction of its box on each
  // side (exact for a planar boundary), so intensities fall off over one voxel as a scanner's.
  bool partial_volume = true;
  bool with_intensity = true;  // false: a label-only volume
  std::uint64_t seed = 1;
  int threads = 0;
};

// The analytic answer for one view, computed by ray casting the ellipsoids exactly.
struct Truth {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> substance;  // frontmost contributing substance index, -1 none
  std::vector<float> depth_mm;          // view-space depth (BSR's convention), +inf none
  std::vector<glm::vec3> normal;        // world normal, facing the viewer
  std::vector<glm::dvec3> colour;       // eqs. 8-10 in double, over the background
  std::vector<double> opacity;
  std::vector<std::uint8_t> in_clip;   // 1 where the pixel is inside the clip polygon
  std::vector<glm::dvec3> clip_point;  // world point on the clip plane (in_clip pixels)
  // The analytic intensity there, normalised by the grid's intensity range (NaN elsewhere).
  std::vector<double> clip_intensity;
};

class Phantom {
 public:
  // The default head: skin, skull, csf, left and right brain, ventricles, eyes and a
  // lesion, in LPS millimetres centred on the origin (about 160 x 200 x 190 mm).
  static Phantom head();
  // The head scaled to fill `fill` of the smallest extent of the grid (spacing * dims).
  static Phantom head_for_grid(const std::int64_t dims[3], const glm::dvec3& spacing,
                               double fill = 0.92);
  // A gyrified cortex: a folded grey-matter ribbon 3 mm thick along the radius (1.4-3 mm
  // along the surface normal, thinnest on the steepest sulcal walls) around a white-matter
  // core folded alike, about 140 x 172 x 128 mm, with gyri about 12 mm wide and sulci up to
  // 15 mm deep. Real cortex is the hardest case for normals and for speed: nearly every
  // voxel of a 2-3 voxel ribbon is a surface voxel.
  static Phantom cortex();
  // The cortex scaled as head_for_grid scales the head (the ribbon scales with it).
  static Phantom cortex_for_grid(const std::int64_t dims[3], const glm::dvec3& spacing,
                                 double fill = 0.92);

  Phantom scaled(double factor) const;
  const std::vector<Shape>& shapes() const { return shapes_; }

  // One substance per label, in label order, with the phantom's colours.
  std::vector<Substance> substances() const { return substances_; }

  std::uint16_t label_at(const glm::dvec3& world) const;
  float intensity_at(const glm::dvec3& world) const;  // piecewise constant, no blur

  // A grid of dims x spacing centred on the origin, identity direction.
  Volume rasterise(const std::int64_t dims[3], const glm::dvec3& spacing,
                   const RasterOptions& options = {}) const;

  // Exact frontmost surfaces, depths, normals, and the composited eq. 8-10 image for the
  // same view, substances, light and clip as a Renderer over `grid` would use.
  Truth trace(const Volume& grid, const std::vector<Substance>& substances, const View& view,
              const Light& light, const std::optional<ClipPolygon>& clip,
              const glm::vec3& background = glm::vec3(0.0f)) const;

 private:
  // Scaled to fill `fill` of the grid's smallest extent.
  Phantom fitted(const std::int64_t dims[3], const glm::dvec3& spacing, double fill) const;

  std::vector<Shape> shapes_;
  std::vector<Substance> substances_;
};

// Eq. 8 written again for the truth, apart from the renderer's shade_eq8 (bsr/shading.hpp) so
// that an error there shows against the truth: in double precision, the specular term through
// mu = 2 theta itself (eq. 7: cos mu = cos(2 acos(G.S))) and std::pow, the same conventions
// (G flipped toward the viewer; a reflection past 90 degrees from the line of sight, cos mu < 0,
// reflects nothing; I_i scaled by K so that the volume's front receives I_i).
double reference_eq8(const Substance& s, const Light& light, double cos_theta,
                     double depth_from_front_mm);

// The built-in scene: the head scaled to fill a grid, rasterised, with its substances.
struct Scene {
  Phantom phantom;
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
};

Scene make_head_scene(const std::int64_t dims[3], const glm::dvec3& spacing,
                      const RasterOptions& options = {});
// The same for the gyrified cortex (Phantom::cortex_for_grid).
Scene make_cortex_scene(const std::int64_t dims[3], const glm::dvec3& spacing,
                        const RasterOptions& options = {});

}  // namespace bsr::phantom
