// Stage 1: the surface voxels of every substance and their six-face masks (the normals and
// offsets: surface_stage.cpp).
#include <algorithm>
#include <array>
#include <cassert>
#include <limits>
#include <vector>

#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

// A surface voxel found by the slab pass, before it is sorted into its substance's set.
struct Found {
  VoxelPos pos;
  std::uint16_t substance;
  std::uint8_t faces;
  std::array<std::uint8_t, 6> across;  // SurfaceSet::across
};

// One z-slab of the label volume. A voxel belongs to V_S when some voxel of its 26-
// neighbourhood has another label; voxels on the grid's border count as bordering the
// outside. The face test comes first because it also yields the open-face mask, and only a
// voxel with all six faces closed needs the 20 edge and corner neighbours (`whole`). The slab's
// voxels go to one list whatever their substance, and count[s] counts substance s's.
void surfaces_in_slab(const Volume& vol, const std::vector<std::uint16_t>& lut, std::int64_t z0,
                      std::int64_t z1, std::vector<Found>& found, std::size_t* count) {
  const std::int64_t nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2];
  const std::int64_t sy = nx, sz = nx * ny;
  const std::uint16_t* lab = vol.labels.data();
  // Whether the eight voxels around voxel idx in its x = const cross-section hold label l. A
  // voxel with six closed faces is interior exactly when this holds at x - 1, x and x + 1 (its
  // x neighbours hold its label, so their cross-sections with its own are its 26-
  // neighbourhood): along a run of such voxels each cross-section is compared once, 8
  // comparisons a voxel against the 20 edge and corner neighbours read for each before.
  const auto whole = [&](std::int64_t idx, std::uint16_t l) {
    const std::uint16_t* c = lab + idx;
    return ((c[-sy - sz] == l) & (c[-sz] == l) & (c[sy - sz] == l) & (c[-sy] == l) & (c[sy] == l) &
            (c[sz - sy] == l) & (c[sz] == l) & (c[sy + sz] == l)) != 0;
  };
  // The faces of voxel (x, y, z) whose neighbour does not hold label l (or lies off the grid),
  // on every axis but `skip` (-1: all six; an axis: the four SurfaceSet::across keeps).
  const auto open_faces = [&](std::int64_t x, std::int64_t y, std::int64_t z, std::uint16_t l,
                              int skip) {
    const std::int64_t idx = x + y * sy + z * sz;
    std::uint8_t open = 0;
    if (skip != 0) {
      if (x + 1 >= nx || lab[idx + 1] != l) open |= face_bit(0, false);
      if (x == 0 || lab[idx - 1] != l) open |= face_bit(0, true);
    }
    if (skip != 1) {
      if (y + 1 >= ny || lab[idx + sy] != l) open |= face_bit(1, false);
      if (y == 0 || lab[idx - sy] != l) open |= face_bit(1, true);
    }
    if (skip != 2) {
      if (z + 1 >= nz || lab[idx + sz] != l) open |= face_bit(2, false);
      if (z == 0 || lab[idx - sz] != l) open |= face_bit(2, true);
    }
    return open;
  };
  for (std::int64_t z = z0; z < z1; ++z) {
    for (std::int64_t y = 0; y < ny; ++y) {
      const std::int64_t row = y * sy + z * sz;
      // The cross-sections at x - 1, x and x + 1 of the last voxel tested with six closed
      // faces, at x = at (none yet in this row: at = -2).
      std::int64_t at = -2;
      bool w_lo = false, w_mid = false, w_hi = false;
      for (std::int64_t x = 0; x < nx; ++x) {
        const std::int64_t idx = row + x;
        const std::uint16_t l = lab[idx];
        const std::uint16_t s = lut[l];
        if (s == kNoSubstanceIndex) continue;
        const std::uint8_t open = open_faces(x, y, z, l, -1);
        if (open == 0) {
          // Six closed faces: all 26 neighbours lie on the grid.
          if (at == x - 1) {
            w_lo = w_mid;
            w_mid = w_hi;
          } else {
            w_lo = whole(idx - 1, l);
            w_mid = whole(idx, l);
          }
          w_hi = whole(idx + 1, l);
          at = x;
          if (w_lo && w_mid && w_hi) continue;
        }
        // Across each closed face, the neighbour's own open faces off that face's axis
        // (SurfaceSet::across).
        std::array<std::uint8_t, 6> across{};
        if ((open & face_bit(0, false)) == 0) across[0] = open_faces(x + 1, y, z, l, 0);
        if ((open & face_bit(0, true)) == 0) across[1] = open_faces(x - 1, y, z, l, 0);
        if ((open & face_bit(1, false)) == 0) across[2] = open_faces(x, y + 1, z, l, 1);
        if ((open & face_bit(1, true)) == 0) across[3] = open_faces(x, y - 1, z, l, 1);
        if ((open & face_bit(2, false)) == 0) across[4] = open_faces(x, y, z + 1, l, 2);
        if ((open & face_bit(2, true)) == 0) across[5] = open_faces(x, y, z - 1, l, 2);
        found.push_back({{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                          static_cast<std::uint16_t>(z)},
                         s,
                         open,
                         across});
        ++count[s];
      }
    }
  }
}

}  // namespace

// Two parallel passes whatever the substance count: each slab finds its surface voxels into
// one list, then each slab scatters its list into the substances' sets at offsets from a
// prefix sum over (substance, slab). Slab order within each set keeps the sets sorted by
// linear index for any thread count, and nothing is allocated per (slab, substance) pair
// beyond a counter (with per-substance lists and a parallel region per substance's normals,
// 365 labels cost 1.46x what 3 labels with the same surface voxels do; stage 1 whole, with
// compute_normals' slice order, 1.00-1.02x: BM_SurfaceDeterminationLabels). The scatter also
// takes each slab's box of the voxels it places, so the occupied box costs no pass of its own.
OccupiedBox determine_surfaces(const Volume& volume, const std::vector<std::uint16_t>& lut,
                               std::vector<SurfaceSet>& out, int threads) {
  assert(lut.size() == 65536);
  const std::size_t nsub = out.size();
  const std::int64_t nz = volume.dims[2];
  const int slabs =
      static_cast<int>(std::min<std::int64_t>(nz, std::int64_t{4} * std::max(1, threads)));
  const auto nslab = static_cast<std::size_t>(slabs);
  std::vector<std::vector<Found>> found(nslab);
  // count[slab * nsub + s], then each slab's first index in substance s's set.
  std::vector<std::size_t> at(nslab * nsub, 0);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int s = 0; s < slabs; ++s) {
    const std::int64_t z0 = nz * s / slabs;
    const std::int64_t z1 = nz * (s + 1) / slabs;
    surfaces_in_slab(volume, lut, z0, z1, found[static_cast<std::size_t>(s)],
                     at.data() + static_cast<std::size_t>(s) * nsub);
  }
  for (std::size_t sub = 0; sub < nsub; ++sub) {
    std::size_t total = 0;
    for (std::size_t s = 0; s < nslab; ++s) {
      const std::size_t n = at[s * nsub + sub];
      at[s * nsub + sub] = total;
      total += n;
    }
    SurfaceSet& dst = out[sub];
    dst.clear();
    dst.pos.resize(total);
    dst.faces.resize(total);
    dst.normal.resize(total);
    dst.plane.resize(total);
    dst.unit_normal.resize(total);
    dst.across.resize(total);
  }
  // Each slab's box, then their union; `none` holds nothing and adds nothing to a union.
  const OccupiedBox none{glm::ivec3(std::numeric_limits<int>::max()),
                         glm::ivec3(std::numeric_limits<int>::min())};
  const auto add = [](OccupiedBox& box, const glm::ivec3& lo, const glm::ivec3& hi) {
    box.lo = glm::min(box.lo, lo);
    box.hi = glm::max(box.hi, hi);
  };
  std::vector<OccupiedBox> boxes(nslab, none);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int s = 0; s < slabs; ++s) {
    std::size_t* cursor = at.data() + static_cast<std::size_t>(s) * nsub;
    OccupiedBox box = none;  // a local, not boxes[s]: neighbouring slabs share a cache line
    for (const Found& f : found[static_cast<std::size_t>(s)]) {
      const std::size_t i = cursor[f.substance]++;
      out[f.substance].pos[i] = f.pos;
      out[f.substance].faces[i] = f.faces;
      out[f.substance].across[i] = f.across;
      const glm::ivec3 p(f.pos.x, f.pos.y, f.pos.z);
      add(box, p, p);
    }
    boxes[static_cast<std::size_t>(s)] = box;
  }
  OccupiedBox box = none;
  for (const OccupiedBox& b : boxes) add(box, b.lo, b.hi);
  return box;
}

}  // namespace bsr::detail
