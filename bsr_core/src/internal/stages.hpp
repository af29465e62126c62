#pragma once
// The pipeline's stage entry points (one source file each). Each validates its inputs
// with assertions (the Renderer has validated the user's values) and runs parallel passes
// with OpenMP; none depends on the thread count for its result.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"
#include "bsr/frame.hpp"
#include "bsr/light.hpp"
#include "bsr/normal_codec.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "internal/footprint_table.hpp"
#include "internal/substance_buffer.hpp"
#include "internal/surface_set.hpp"
#include "internal/view_transform.hpp"

namespace bsr::detail {

inline constexpr std::uint16_t kNoSubstanceIndex = 0xFFFF;

// Stage 1a: V_S of every substance in one pass over the labels. label_to_substance maps
// each of the 65536 label values to a substance index or kNoSubstanceIndex.
void determine_surfaces(const Volume& volume, const std::vector<std::uint16_t>& label_to_substance,
                        std::vector<SurfaceSet>& out, int threads);

// Stage 1b: normals of one substance's surface voxels by its surface character.
void compute_normals(const Volume& volume, std::uint16_t label, SurfaceCharacter character,
                     NormalEncoding encoding, SurfaceSet& set, int threads);

struct ProjectionResult {
  std::uint64_t projected = 0;
  std::uint64_t back_facing = 0;
  std::uint64_t off_screen = 0;
  float u_min = 0, u_max = -1, v_min = 0, v_max = -1;  // empty when u_max < u_min
};

// Stage 2: eq. 4 for every surface voxel with an open face toward the viewer and a
// footprint on the screen; chunk c's records are out[c * chunk, c * chunk + counts[c]). The
// list is walked backwards where that brings the nearer slices first (projection_stage.cpp).
ProjectionResult project_voxels(const SurfaceSet& set, const ViewTransform& vt,
                                const FootprintTable& footprint, std::vector<ProjectedVoxel>& out,
                                std::vector<std::uint32_t>& chunk_counts, std::size_t chunk,
                                int threads);

struct SplatOptions {
  bool surface = true;  // Footprint::Surface; false: Footprint::Box
  double margin_px = 0.25;
  NormalEncoding encoding = NormalEncoding::Octahedral;
};

// Stage 3: splat each projected voxel's footprint into the substance's z-buffer. Returns how
// many voxels it skipped as hidden by nearer voxels already in the buffer.
std::uint64_t splat_voxels(const SurfaceSet& set, const SplatOptions& options,
                           const std::vector<ProjectedVoxel>& projected,
                           const std::vector<std::uint32_t>& chunk_counts, std::size_t chunk,
                           const ProjectionResult& extent, const ViewTransform& vt,
                           const FootprintTable& footprint, SubstanceBuffer& buffer, int threads);

// Stage 4's view term, G.S = |n . forward| (the normal flipped toward the viewer), for each
// of the 65536 normal codes: once per view for every substance, so that shading looks it up
// instead of decoding a normal per pixel.
void facing_table(const ViewTransform& vt, NormalEncoding encoding, std::vector<float>& out,
                  int threads);

// Stage 4: eq. 8 for every covered pixel of one substance; facing from facing_table().
void shade_buffer(const SurfaceSet& set, const Substance& substance, const Light& light,
                  const ViewTransform& vt, const std::vector<float>& facing,
                  SubstanceBuffer& buffer, int threads);

// The clip polygon scan-converted for one view (part of stage 5).
struct ClipRaster {
  bool active = false;
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<float> depth_mm;      // NaN outside the polygon
  std::vector<std::int64_t> voxel;  // nearest voxel to the plane point, -1 outside the grid
  glm::vec3 normal_world{0.0f};     // plane normal facing the viewer
};

ClipRaster rasterise_clip(const Volume& volume, const ClipPolygon& polygon, const ViewTransform& vt,
                          int threads);

struct CompositeInputs {
  const Volume* volume = nullptr;
  const std::vector<Substance>* substances = nullptr;
  const std::vector<SurfaceSet>* surfaces = nullptr;
  const std::vector<SubstanceBuffer>* buffers = nullptr;
  const std::vector<std::uint16_t>* label_to_substance = nullptr;
  // Table 1's center/window work on intensities normalised to [0, 1] by the volume's range:
  // normalised = (I - intensity_min) * intensity_scale.
  float intensity_min = 0.0f;
  float intensity_scale = 1.0f;
  const ClipRaster* clip = nullptr;
  const ClipPolygon* clip_paint = nullptr;  // paint mode and colour; null without a clip
  const ViewTransform* vt = nullptr;
  NormalEncoding normal_encoding = NormalEncoding::Octahedral;
  glm::vec3 background{0.0f};
  bool output_normals = false;
};

// Stage 5: front-to-back compositing across the substance buffers (eqs. 9-10) with the
// clip polygon, onto the background.
void composite(const CompositeInputs& in, Frame& frame, int threads);

}  // namespace bsr::detail
