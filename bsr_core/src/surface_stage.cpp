// Stage 1: surface voxels, six-face masks and normals.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include <omp.h>

#include "bsr/gradient.hpp"
#include "internal/gradient_kernel.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

// One z-slab of the label volume. A voxel belongs to V_S when some voxel of its 26-
// neighbourhood has another label; voxels on the grid's border count as bordering the
// outside. The face test comes first because it also yields the open-face mask, and only a
// voxel with all six faces closed needs the 20 edge and corner neighbours.
void surfaces_in_slab(const Volume& vol, const std::vector<std::uint16_t>& lut, std::int64_t z0,
                      std::int64_t z1, std::vector<SurfaceSet>& out) {
  const std::int64_t nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2];
  const std::int64_t sy = nx, sz = nx * ny;
  const std::uint16_t* lab = vol.labels.data();
  std::int64_t diag[20];
  int nd = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (std::abs(dx) + std::abs(dy) + std::abs(dz) >= 2) diag[nd++] = dx + dy * sy + dz * sz;
      }
    }
  }
  assert(nd == 20);
  for (std::int64_t z = z0; z < z1; ++z) {
    for (std::int64_t y = 0; y < ny; ++y) {
      const std::int64_t row = y * sy + z * sz;
      for (std::int64_t x = 0; x < nx; ++x) {
        const std::int64_t idx = row + x;
        const std::uint16_t l = lab[idx];
        const std::uint16_t s = lut[l];
        if (s == kNoSubstanceIndex) continue;
        std::uint8_t open = 0;
        if (x + 1 >= nx || lab[idx + 1] != l) open |= face_bit(0, false);
        if (x == 0 || lab[idx - 1] != l) open |= face_bit(0, true);
        if (y + 1 >= ny || lab[idx + sy] != l) open |= face_bit(1, false);
        if (y == 0 || lab[idx - sy] != l) open |= face_bit(1, true);
        if (z + 1 >= nz || lab[idx + sz] != l) open |= face_bit(2, false);
        if (z == 0 || lab[idx - sz] != l) open |= face_bit(2, true);
        bool surface = open != 0;
        if (!surface) {
          // All six face neighbours exist, so all 26 do.
          for (int d = 0; d < 20; ++d) {
            if (lab[idx + diag[d]] != l) {
              surface = true;
              break;
            }
          }
        }
        if (!surface) continue;
        SurfaceSet& set = out[s];
        set.x.push_back(static_cast<std::uint16_t>(x));
        set.y.push_back(static_cast<std::uint16_t>(y));
        set.z.push_back(static_cast<std::uint16_t>(z));
        set.faces.push_back(open);
      }
    }
  }
}

}  // namespace

void determine_surfaces(const Volume& volume, const std::vector<std::uint16_t>& lut,
                        std::vector<SurfaceSet>& out, int threads) {
  assert(lut.size() == 65536);
  const std::size_t nsub = out.size();
  for (auto& s : out) s.clear();
  const std::int64_t nz = volume.dims[2];
  const int slabs = static_cast<int>(std::min<std::int64_t>(nz, std::max(1, threads) * 4));
  // Per-slab lists concatenated in slab order keep every list sorted by linear index,
  // independent of which thread ran which slab.
  std::vector<std::vector<SurfaceSet>> parts(static_cast<std::size_t>(slabs),
                                             std::vector<SurfaceSet>(nsub));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int s = 0; s < slabs; ++s) {
    const std::int64_t z0 = nz * s / slabs;
    const std::int64_t z1 = nz * (s + 1) / slabs;
    surfaces_in_slab(volume, lut, z0, z1, parts[static_cast<std::size_t>(s)]);
  }
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (std::size_t sub = 0; sub < nsub; ++sub) {
    SurfaceSet& dst = out[sub];
    std::size_t total = 0;
    for (const auto& p : parts) total += p[sub].size();
    dst.x.reserve(total);
    dst.y.reserve(total);
    dst.z.reserve(total);
    dst.faces.reserve(total);
    for (auto& p : parts) {
      const SurfaceSet& src = p[sub];
      dst.x.insert(dst.x.end(), src.x.begin(), src.x.end());
      dst.y.insert(dst.y.end(), src.y.begin(), src.y.end());
      dst.z.insert(dst.z.end(), src.z.begin(), src.z.end());
      dst.faces.insert(dst.faces.end(), src.faces.begin(), src.faces.end());
    }
    dst.normal.assign(total, 0);
  }
}

void compute_normals(const Volume& volume, std::uint16_t label, SurfaceCharacter character,
                     NormalEncoding encoding, SurfaceSet& set, int threads) {
  const auto n = static_cast<std::int64_t>(set.size());
  set.normal.resize(set.size());
  const bool has_intensity = volume.has_intensity();
  const GradientKernel intensity_kernel =
      GradientKernel::for_character(character, volume.spacing, 0);
  const GradientKernel label_kernel = GradientKernel::for_character(character, volume.spacing, 1);
  // Gradients are per grid axis; in the world they transform with the inverse transpose of
  // the direction matrix (the identity's own transpose when it is orthonormal).
  const glm::dmat3 to_world = glm::transpose(glm::inverse(volume.direction));
  const float* data = has_intensity ? volume.intensity.data() : nullptr;
  const std::uint16_t* labels = volume.labels.data();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t v = 0; v < n; ++v) {
    const std::int64_t i = set.x[static_cast<std::size_t>(v)];
    const std::int64_t j = set.y[static_cast<std::size_t>(v)];
    const std::int64_t k = set.z[static_cast<std::size_t>(v)];
    glm::dvec3 g(0.0);
    if (has_intensity) {
      g = intensity_kernel.apply(volume.dims, i, j, k,
                                 [data](std::int64_t idx) { return static_cast<double>(data[idx]); });
    }
    // Where the intensity is flat (a constant image, or two substances of equal intensity)
    // the label mask still has a boundary: fall back to it rather than encode a zero vector.
    if (!(glm::length(g) > 1e-9)) {
      g = label_kernel.apply(volume.dims, i, j, k, [labels, label](std::int64_t idx) {
        return labels[idx] == label ? 1.0 : 0.0;
      });
    }
    const glm::dvec3 world = to_world * g;
    set.normal[static_cast<std::size_t>(v)] = encode_normal(world, encoding);
  }
}

}  // namespace bsr::detail
