// Stage 2: voxel projection (eq. 4) with face and screen culling.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

#include "internal/stages.hpp"

namespace bsr::detail {

std::size_t project_begin(const SurfaceSet& set, std::size_t chunk, ProjectionOutput& out) {
  assert(chunk > 0 && chunk % kRunLength == 0);
  const std::size_t n = set.size();
  const std::size_t chunks = (n + chunk - 1) / chunk;
  out.chunk = chunk;
  out.projected.resize(n);
  out.chunk_counts.assign(chunks, 0);
  out.runs.resize(chunks * (chunk / kRunLength));
  out.partial.assign(chunks, ProjectionPartial{});
  return chunks;
}

void project_chunk(const SurfaceSet& set, const ViewTransform& vt, const FootprintTable& footprint,
                   std::size_t c, ProjectionOutput& out) {
  const std::size_t n = set.size();
  const std::size_t chunk = out.chunk;
  assert(c < out.chunk_counts.size());
  const std::size_t runs_per_chunk = chunk / kRunLength;
  const std::uint8_t visible = vt.visible_faces;
  // A footprint reaching past the screen by less than its half extent still touches it.
  const double lo_u = -footprint.half_width() - 1.0;
  const double hi_u = vt.width + footprint.half_width() + 1.0;
  const double lo_v = -footprint.half_height() - 1.0;
  const double hi_v = vt.height + footprint.half_height() + 1.0;
  const glm::dvec3& b = vt.b;
  const glm::dvec3* const tx = vt.axis_terms[0].data();
  const glm::dvec3* const ty = vt.axis_terms[1].data();
  const glm::dvec3* const tz = vt.axis_terms[2].data();
  // The list runs along x in rows of increasing y in slices of increasing z. Walked
  // backwards where the depth w falls with z (nearer is smaller), the slices come
  // nearest-first, and so do the voxels whose occluders of the same substance lie in nearer
  // slices: splatting then finds most hidden voxels already covered and skips them. Rows and
  // voxels within a slice follow the slices' direction, nearest-first in half the views;
  // walking slices and rows each their own way reads the list in jumps, which measured
  // slower than the better order gains.
  const bool reverse = vt.a[2][2] < 0.0;

  ProjectionPartial p;
  // Chunk c holds walking positions [begin, end); position j is voxel j, or n - 1 - j.
  const std::size_t begin = c * chunk;
  const std::size_t end = std::min(n, begin + chunk);
  ProjectedVoxel* dst = out.projected.data() + begin;
  std::uint32_t count = 0;
  const std::ptrdiff_t step = reverse ? -1 : 1;
  const auto first = static_cast<std::ptrdiff_t>(reverse ? n - 1 - begin : begin);
  // Pass 1, branch-free: the voxels with an open face toward the viewer (the paper's
  // neighbour determination: a voxel whose open faces all face away is hidden by its own
  // substance). Along the list the answer flips every few voxels, so as a branch in the
  // projection loop it was mispredicted often.
  thread_local std::vector<std::uint32_t> facing;
  facing.resize(end - begin);
  std::uint32_t nfacing = 0;
  for (std::ptrdiff_t pos = first, left = static_cast<std::ptrdiff_t>(end - begin); left > 0;
       pos += step, --left) {
    const auto i = static_cast<std::size_t>(pos);
    facing[nfacing] = static_cast<std::uint32_t>(i);
    nfacing += static_cast<std::uint32_t>((set.faces[i] & visible) != 0);
  }
  p.back = (end - begin) - nfacing;
  // Pass 2: eq. 4 for those, and the screen test.
  for (std::uint32_t k = 0; k < nfacing; ++k) {
    const std::uint32_t i = facing[k];
    const VoxelPos& at = set.pos[i];
    assert(at.x < vt.axis_terms[0].size() && at.y < vt.axis_terms[1].size() &&
           at.z < vt.axis_terms[2].size());
    // Eq. 4: t(p) = A p + b, as ((a[0] x + a[1] y) + a[2] z) + b (ViewTransform::axis_terms).
    const glm::dvec3& px = tx[at.x];
    const glm::dvec3& py = ty[at.y];
    const glm::dvec3& pz = tz[at.z];
    const double u = px.x + py.x + pz.x + b.x;
    const double v = px.y + py.y + pz.y + b.y;
    if (u < lo_u || u > hi_u || v < lo_v || v > hi_v) {
      ++p.off;
      continue;
    }
    const double w = px.z + py.z + pz.z + b.z;
    dst[count++] = {static_cast<float>(u), static_cast<float>(v), static_cast<float>(w), i};
  }
  // Pass 3: the bounds of every run of kRunLength records, each record's (u, v, w) as three
  // lanes of one vector min and max (the fourth lane, the index, is not read).
  using Lanes = float __attribute__((vector_size(16)));
  static_assert(sizeof(ProjectedVoxel) == sizeof(Lanes) && offsetof(ProjectedVoxel, u) == 0 &&
                offsetof(ProjectedVoxel, v) == 4 && offsetof(ProjectedVoxel, w) == 8);
  ProjectedRun* const run_out = out.runs.data() + c * runs_per_chunk;
  for (std::uint32_t r0 = 0; r0 < count; r0 += kRunLength) {
    const std::uint32_t r1 = std::min(count, r0 + kRunLength);
    // Seeded as ProjectedRun is, so that each lane is std::min / std::max in record order.
    constexpr float kMax = std::numeric_limits<float>::max();
    Lanes lo = {kMax, kMax, kMax, kMax}, hi = {-kMax, -kMax, -kMax, -kMax};
    for (std::uint32_t k = r0; k < r1; ++k) {
      Lanes rec;
      __builtin_memcpy(&rec, &dst[k], sizeof(rec));
      lo = rec < lo ? rec : lo;
      hi = hi < rec ? rec : hi;
    }
    ProjectedRun run;
    run.u0 = lo[0];
    run.v0 = lo[1];
    run.w0 = lo[2];
    run.u1 = hi[0];
    run.v1 = hi[1];
    run.w1 = hi[2];
    run_out[r0 / kRunLength] = run;
    p.u0 = std::min(p.u0, run.u0);
    p.u1 = std::max(p.u1, run.u1);
    p.v0 = std::min(p.v0, run.v0);
    p.v1 = std::max(p.v1, run.v1);
  }
  p.projected = count;
  out.chunk_counts[c] = count;
  out.partial[c] = p;
}

ProjectionResult project_finish(const ProjectionOutput& out) {
  ProjectionResult r;
  r.u_min = r.v_min = std::numeric_limits<float>::max();
  r.u_max = r.v_max = -std::numeric_limits<float>::max();
  for (const ProjectionPartial& p : out.partial) {
    r.projected += p.projected;
    r.back_facing += p.back;
    r.off_screen += p.off;
    r.u_min = std::min(r.u_min, p.u0);
    r.u_max = std::max(r.u_max, p.u1);
    r.v_min = std::min(r.v_min, p.v0);
    r.v_max = std::max(r.v_max, p.v1);
  }
  if (r.projected == 0) {
    r.u_min = r.v_min = 0.0f;
    r.u_max = r.v_max = -1.0f;
  }
  return r;
}

}  // namespace bsr::detail
