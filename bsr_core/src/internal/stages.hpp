#pragma once
// The pipeline's stage entry points (one source file each). Each validates its inputs
// with assertions (the Renderer has validated the user's values) and runs parallel passes
// with OpenMP; none depends on the thread count for its result.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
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

// Past this remaining transmittance nothing behind can move an 8-bit channel by half a
// level, so the pixel is saturated and compositing stops (the paper's FTB stopping rule).
inline constexpr float kSaturated = 1.0f / 512.0f;

// The grid positions of every substance's voxels lie in [lo, hi] (inclusive; lo > hi on some
// axis when there are none): the box of the surface voxels, which hold each substance's
// extremes (a voxel on the grid's border is a surface voxel, surface_voxels.cpp).
struct OccupiedBox {
  glm::ivec3 lo{0}, hi{-1};
  bool empty() const { return hi.x < lo.x || hi.y < lo.y || hi.z < lo.z; }
};

// Stage 1a: V_S of every substance in one pass over the labels. label_to_substance maps
// each of the 65536 label values to a substance index or kNoSubstanceIndex. Returns the box of
// every substance's surface voxels, found on the way (rasterise_clip's bound).
OccupiedBox determine_surfaces(const Volume& volume,
                               const std::vector<std::uint16_t>& label_to_substance,
                               std::vector<SurfaceSet>& out, int threads);

// Stage 1b: the normals and sub-voxel offsets of the surface voxels of `count` substances
// (each by its own surface character), in one parallel region.
struct NormalRequest {
  std::uint16_t label = 0;
  SurfaceCharacter character = SurfaceCharacter::Normal;
  SurfaceSet* set = nullptr;
};
// `plateaus`: each label's interior mean intensity, which the thick-slice ramp fit and a hollow
// wall's sub-voxel offset need; an empty vector is filled on first need (a volume with
// intensity) and then reused, so a later request (one substance's
// surface character changed) does not pass over the volume again. It belongs to `volume`.
// `curvature`: whether to estimate SurfacePlane::curvature too (stage 1c), which only the
// Surface footprint's rim test reads; without it the curvatures are left as they are.
void compute_normals(const Volume& volume, const NormalRequest* requests, std::size_t count,
                     NormalEncoding encoding, bool curvature, int threads,
                     std::vector<double>& plateaus);

// Stage 1c, run by compute_normals once every normal of the set is known:
// SurfacePlane::curvature of the voxels set[begin, end), one slice's run of the set
// (surface_curvature.cpp).
void estimate_curvature(const Volume& volume, SurfaceSet& set, std::size_t begin, std::size_t end);

struct ProjectionResult {
  std::uint64_t projected = 0;
  std::uint64_t back_facing = 0;
  std::uint64_t off_screen = 0;
  float u_min = 0, u_max = -1, v_min = 0, v_max = -1;  // empty when u_max < u_min
};

// Stage 2: eq. 4 for every surface voxel with an open face toward the viewer and a
// footprint on the screen. Chunk c's records are projected[c * chunk, c * chunk +
// chunk_counts[c]), and the bounds of its r-th run of kRunLength records are
// runs[c * (chunk / kRunLength) + r]. The list is walked backwards where that brings the
// nearer slices first (projection_stage.cpp).
struct ProjectionPartial {  // one chunk's share of a ProjectionResult
  std::uint64_t projected = 0, back = 0, off = 0;
  float u0 = std::numeric_limits<float>::max(), u1 = -std::numeric_limits<float>::max();
  float v0 = std::numeric_limits<float>::max(), v1 = -std::numeric_limits<float>::max();
};
struct ProjectionOutput {  // one substance's, reused from view to view
  std::size_t chunk = 0;
  std::vector<ProjectedVoxel> projected;
  std::vector<std::uint32_t> chunk_counts;
  std::vector<ProjectedRun> runs;
  std::vector<ProjectionPartial> partial;
};
// In steps, so that one parallel region runs the chunks of every substance of a frame
// (renderer.cpp): project_begin sizes `out` and returns the chunk count; project_chunk
// projects chunk c (distinct chunks may run at once); project_finish sums the chunks.
std::size_t project_begin(const SurfaceSet& set, std::size_t chunk, ProjectionOutput& out);
void project_chunk(const SurfaceSet& set, const ViewTransform& vt, const FootprintTable& footprint,
                   std::size_t c, ProjectionOutput& out);
ProjectionResult project_finish(const ProjectionOutput& out);

struct SplatOptions {
  bool surface = true;     // Footprint::Surface; false: Footprint::Box
  double margin_px = 0.1;  // RendererOptions::surface_margin_px
};

// Stage 3: splat each projected voxel's footprint into the substance's z-buffer, in steps
// as stage 2's: splat_begin sizes and clears the buffer for the projection's extent and
// returns its row count (0: nothing to splat); splat_rows splats every voxel's footprint
// rows within buffer rows [lo, hi) (distinct row ranges may run at once) and returns how
// many voxels it skipped as hidden, of those whose centre row lies in them, so that the
// ranges' counts add up to each voxel once; splat_finish refills the pixels the Surface
// footprint's trim emptied inside the silhouette and lists the covered tiles. Row ranges run
// at once are given distinct band numbers below the bands passed to splat_begin.
int splat_begin(const ProjectionResult& extent, const ViewTransform& vt,
                const FootprintTable& footprint, SubstanceBuffer& buffer, int bands);
std::uint64_t splat_rows(const SurfaceSet& set, const SplatOptions& options,
                         const ProjectionOutput& projection, const ViewTransform& vt,
                         const FootprintTable& footprint, SubstanceBuffer& buffer, int lo, int hi,
                         int band);
void splat_finish(const ViewTransform& vt, SubstanceBuffer& buffer);

// floor() without a libm call on baseline x86-64 (no SSE4.1 round instruction): the splat's and
// stage 4b's voxel selection's screen positions.
inline int floor_to_int(float f) {
  const int i = static_cast<int>(f);
  return i - (static_cast<float>(i) > f ? 1 : 0);
}

// Stage 4's view term, G.S = |n . forward| (the normal flipped toward the viewer), of a
// surface voxel's decoded normal (SurfaceSet::unit_normal). The view's forward axis is
// view_forward(vt). Stage 4 and stage 4b (cut_stage.cpp) both shade with it, so that their
// shades are the same bits.
inline glm::vec3 view_forward(const ViewTransform& vt) {
  return glm::vec3(glm::dvec3(vt.rotation[0][2], vt.rotation[1][2], vt.rotation[2][2]));
}
inline float facing_of(const glm::vec3& unit_normal, const glm::vec3& forward) {
  return std::abs(glm::dot(unit_normal, forward));
}

// Stage 4: eq. 8 for the covered pixels [begin, end) of one substance's buffer (in buffer
// order; distinct ranges may run at once).
void shade_pixels(const SurfaceSet& set, const Substance& substance, const Light& light,
                  const ViewTransform& vt, SubstanceBuffer& buffer, std::size_t begin,
                  std::size_t end);

// The clip polygon scan-converted for one view (part of stage 5).
struct ClipRaster {
  bool active = false;
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<float> depth_mm;      // NaN outside the polygon
  std::vector<std::int64_t> voxel;  // nearest voxel to the plane point, -1 outside the grid
  glm::vec3 normal_world{0.0f};     // plane normal facing the viewer
  // The plane's depth at any screen point (u, v) in pixels, inside the polygon or not:
  // w = w00 + w_du u + w_dv v (pixel (x, y) has its centre at (x + 0.5, y + 0.5)).
  double w00 = 0.0, w_du = 0.0, w_dv = 0.0;
};

// Into r, reusing its buffers (a clip move allocates nothing once warm). Only the pixels whose
// centre lies in the projection of `occupied`'s voxel boxes are rasterised: elsewhere the plane
// passes through no substance and no substance lies in front of it, so nothing reads the
// raster there (the frog's tissues fill a small part of its grid).
void rasterise_clip(const Volume& volume, const ClipPolygon& polygon, const ViewTransform& vt,
                    const OccupiedBox& occupied, ClipRaster& r, int threads);

// Stage 4b, the layer behind the cut (cut_stage.cpp). Each substance buffer keeps only the
// substance's nearest voxel per pixel; where the clip removes that voxel (it lies in front of
// the plane), the substance's nearest voxel behind the plane is what the cut must show, for
// instance the far wall of a hollow substance seen through its cut. It is found by splatting
// the substance's projected voxels again, keeping only depths at or behind the plane, and only
// where the cut removed the substance's front and lets anything behind it show.

// Where the cut is open, per clip raster pixel: inside the polygon, and the plane passes
// outside the grid, through the background, or through a substance that is hidden, not
// permeable or not opaque enough to saturate the pixel. Behind an opaque cut nothing shows.
// Whether the cut through a substance alone saturates a pixel: compositing paints the cut of a
// visible permeable substance with its opacity (compositing_stage.cpp, paint_cut).
inline bool cut_saturates(const Substance& s) {
  return s.visible && s.permeable && 1.0f - s.opacity < kSaturated;
}

struct CutOpen {
  std::vector<std::uint8_t> open;  // like ClipRaster::depth_mm
  bool any = false;
};
void find_cut_open(const Volume& volume, const ClipRaster& clip,
                   const std::vector<Substance>& substances,
                   const std::vector<std::uint16_t>& label_to_substance, CutOpen& out, int threads);

// Where one substance needs its layer: the open pixels where its front lies in front of the
// plane. The screen in blocks of kCutBlock^2 pixels: `blocks` where a needed pixel's layer is
// found again from nothing, `add_blocks` where the plane came nearer over a needed pixel whose
// layer held the nearest key behind the previous plane (only the voxels between the two planes
// can change it there), and the bounding rectangle of the pixels of both.
inline constexpr int kCutBlock = 4;
struct CutNeed {
  std::vector<std::uint8_t> blocks;      // blocks_x * blocks_y, row-major
  std::vector<std::uint8_t> add_blocks;  // the same
  int blocks_x = 0, blocks_y = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1); empty: none to splat
  bool any() const { return x1 > x0 && y1 > y0; }
};

// The plane's depth over the screen, w = w00 + w_du u + w_dv v (ClipRaster's terms).
struct PlaneDepth {
  double w00 = 0.0, w_du = 0.0, w_dv = 0.0;
};

// One substance's layer behind the cut, kept from one clip move to the next in the same view
// and shading. It covers the front buffer's rectangle. Compositing reads it at the pixels inside
// the polygon; there `key` is exact (the nearest key at or behind the plane) wherever it can
// show: the front lies behind the plane (the front key), the front is empty, or the cut is
// open and the front lies in front of the plane (a needed pixel). Where the cut is opaque it is
// not kept, since the cut is painted first there and saturates the pixel.
struct BehindLayer {
  SubstanceBuffer buffer;  // key and shade; tiles unused (compositing reads the front's)
  // Per pixel: whether key is exact for the plane depth in `plane`, the depth the clip raster
  // gave that pixel in the last build (NaN outside the polygon).
  std::vector<std::uint8_t> valid;
  std::vector<float> plane;
  PlaneDepth last;  // the last build's plane
};

// Reused between builds, so that a clip move allocates nothing once warm.
struct BehindCutScratch {
  std::vector<ProjectedVoxel> selected;
  std::vector<std::uint32_t> selected_counts;
  // The two kinds of needed blocks grown by a footprint.
  std::vector<std::uint8_t> grown, grown_add, grown_rows;
};

// Updates the substance's layer behind the cut for this frame's clip raster and open pixels.
// Each pixel is classified (BehindLayer); a needed pixel keeps its key where that is still the
// nearest behind the plane (the plane went back, not past it), and otherwise is found by
// splatting the projected voxels again (splat_behind_cut): all of them behind the plane that
// reach a pixel found from nothing, and those between the two planes that reach one where the
// plane came nearer. The pixels the splat won are shaded by eq. 8. The keys at the pixels that
// can show are the same bits as a build from nothing (warm = false) gives.
struct BehindCutInputs {
  const SurfaceSet* set = nullptr;
  const Substance* substance = nullptr;
  const Light* light = nullptr;
  const ViewTransform* vt = nullptr;
  SplatOptions splat;
  const std::vector<ProjectedVoxel>* projected = nullptr;
  const std::vector<std::uint32_t>* chunk_counts = nullptr;
  const std::vector<ProjectedRun>* runs = nullptr;
  std::size_t chunk = 0;
  const FootprintTable* footprint = nullptr;
  const ClipRaster* clip = nullptr;
  const CutOpen* open = nullptr;
  const SubstanceBuffer* front = nullptr;
  CutNeed* need = nullptr;
  BehindCutScratch* scratch = nullptr;
  // The layer was last built for this view, this shading of the substance, and a clip.
  bool warm = false;
};
struct BehindCutResult {
  bool needed = false;         // some pixel needs the layer this frame
  std::uint64_t splatted = 0;  // projected voxels splatted again (before the occlusion test)
};
BehindCutResult build_behind_cut(const BehindCutInputs& in, BehindLayer& layer, int threads);

// The splat of build_behind_cut (splat_stage.cpp) into layer.buffer, over need's rows: stores
// only depths at or behind layer.plane, at pixels whose front key the plane cuts away, of the
// voxels that may change a needed pixel (the plane `before` is the last build's, for
// need.add_blocks).
void splat_behind_cut(const SurfaceSet& set, const SplatOptions& options,
                      const std::vector<ProjectedVoxel>& projected,
                      const std::vector<std::uint32_t>& chunk_counts,
                      const std::vector<ProjectedRun>& runs, std::size_t chunk,
                      const ViewTransform& vt, const FootprintTable& footprint,
                      const ClipRaster& clip, const PlaneDepth& before, const CutNeed& need,
                      const SubstanceBuffer& front, BehindLayer& layer, BehindCutScratch& scratch,
                      int threads);

// The projected voxels that may change a needed pixel of the layer behind the cut, into
// scratch.selected and scratch.selected_counts (cut_stage.cpp; splat_behind_cut splats them).
void select_behind_cut(const std::vector<ProjectedVoxel>& projected,
                       const std::vector<std::uint32_t>& chunk_counts,
                       const std::vector<ProjectedRun>& runs, std::size_t chunk,
                       const ViewTransform& vt, const FootprintTable& footprint,
                       const ClipRaster& clip, const PlaneDepth& before, const CutNeed& need,
                       BehindCutScratch& scratch, int threads);

// What compositing leaves in the frame for the next composite into it: the screen tiles it
// wrote whole as background (no substance covered them and no cut was painted there), for
// that frame (its size is the frame's own), background and choice of normals. Such a tile
// that is empty again holds its bits already and is not written again.
struct CompositeKept {
  glm::vec3 background{-1.0f};
  bool normals = false;
  std::vector<std::uint8_t> background_tiles;
};

struct CompositeInputs {
  const Volume* volume = nullptr;
  const std::vector<Substance>* substances = nullptr;
  const std::vector<SurfaceSet>* surfaces = nullptr;
  const std::vector<SubstanceBuffer>* buffers = nullptr;
  // Per substance its layer behind the cut over the front buffer's rectangle, or null where
  // none is needed this frame (then the front buffer is used inside the cut, its voxels in
  // front of the plane removed).
  const std::vector<const SubstanceBuffer*>* behind = nullptr;
  const std::vector<std::uint16_t>* label_to_substance = nullptr;
  // Table 1's center/window work on intensities normalised to [0, 1] by the volume's range:
  // normalised = (I - intensity_min) * intensity_scale.
  float intensity_min = 0.0f;
  float intensity_scale = 1.0f;
  const ClipRaster* clip = nullptr;
  const ClipPolygon* clip_paint = nullptr;  // paint mode and colour; null without a clip
  const ViewTransform* vt = nullptr;
  glm::vec3 background{0.0f};
  bool output_normals = false;
  // Kept with the frame from one composite to the next (null: none kept).
  CompositeKept* kept = nullptr;
};

// Stage 5: front-to-back compositing across the substance buffers (eqs. 9-10) with the
// clip polygon, onto the background.
void composite(const CompositeInputs& in, Frame& frame, int threads);

}  // namespace bsr::detail
