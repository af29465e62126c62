#include "bsr_vtk/plane_slice.hpp"

#include <algorithm>
#include <cmath>

#include "bsr/error.hpp"

namespace bsr::vtk {

namespace {

// Trilinear intensity at a fractional index; false outside the grid's voxel centres.
bool trilinear(const Volume& v, const glm::dvec3& ijk, float* out) {
  const glm::dvec3 hi(static_cast<double>(v.dims[0] - 1), static_cast<double>(v.dims[1] - 1),
                      static_cast<double>(v.dims[2] - 1));
  if (!(ijk.x >= 0.0 && ijk.y >= 0.0 && ijk.z >= 0.0 && ijk.x <= hi.x && ijk.y <= hi.y &&
        ijk.z <= hi.z)) {
    return false;
  }
  std::int64_t i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::min(static_cast<std::int64_t>(ijk[a]), std::max<std::int64_t>(v.dims[a] - 2, 0));
    f[a] = ijk[a] - static_cast<double>(i0[a]);
  }
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    std::int64_t idx[3];
    double w = 1.0;
    for (int a = 0; a < 3; ++a) {
      const bool up = (c >> a) & 1;
      idx[a] = std::min(i0[a] + (up ? 1 : 0), v.dims[a] - 1);
      w *= up ? f[a] : 1.0 - f[a];
    }
    sum +=
        w *
        v.intensity[static_cast<std::size_t>(idx[0] + v.dims[0] * (idx[1] + v.dims[1] * idx[2]))];
  }
  *out = static_cast<float>(sum);
  return true;
}

}  // namespace

Frame plane_slice(const Volume& volume, const IntensityNormalisation& normalise,
                  const std::vector<Substance>& substances, const glm::dvec3& origin,
                  const glm::dvec3& point1, const glm::dvec3& point2, int max_side,
                  float label_fill) {
  volume.validate();
  if (!(label_fill >= 0.0f && label_fill <= 1.0f)) throw Error("slice: label fill must be 0..1");
  const glm::dvec3 e1 = point1 - origin, e2 = point2 - origin;
  const double l1 = glm::length(e1), l2 = glm::length(e2);
  if (!(l1 > 0.0 && l2 > 0.0 && std::isfinite(l1) && std::isfinite(l2))) {
    throw Error("slice: the plane's sides must be finite and non-zero");
  }
  if (max_side < 1 || max_side > 8192) throw Error("slice: max_side must be 1..8192");
  const double texel = std::max(std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z}),
                                std::max(l1, l2) / max_side);
  Frame f;
  f.width = std::clamp(static_cast<int>(std::lround(l1 / texel)), 1, max_side);
  f.height = std::clamp(static_cast<int>(std::lround(l2 / texel)), 1, max_side);
  f.rgba.assign(f.pixel_count() * 4, 255);
  f.substance.assign(f.pixel_count(), Frame::kNoSubstance);
  std::vector<std::int32_t> index_of(65536, Frame::kNoSubstance);
  for (std::size_t s = 0; s < substances.size(); ++s) {
    index_of[substances[s].label] = static_cast<std::int32_t>(s);
  }
  std::vector<float> grey(f.pixel_count(), 0.0f);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const double s = (x + 0.5) / f.width, t = 1.0 - (y + 0.5) / f.height;
      const glm::dvec3 ijk = volume.world_to_index(origin + s * e1 + t * e2);
      const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
      std::int64_t n[3];
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        const double r = std::floor(ijk[a] + 0.5);
        inside = inside && r >= 0.0 && r < static_cast<double>(volume.dims[a]);
        n[a] = static_cast<std::int64_t>(r);
      }
      if (!inside) continue;
      const std::size_t voxel =
          static_cast<std::size_t>(n[0] + volume.dims[0] * (n[1] + volume.dims[1] * n[2]));
      f.substance[i] = volume.labels.empty() ? Frame::kNoSubstance : index_of[volume.labels[voxel]];
      float value = 0.0f;
      if (volume.has_intensity()) {
        if (!trilinear(volume, ijk, &value)) value = volume.intensity[voxel];
        grey[i] = std::clamp(normalise(value), 0.0f, 1.0f);
      }
    }
  }
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
      const std::int32_t s = f.substance[i];
      glm::vec3 c(grey[i]);
      if (s >= 0 && substances[static_cast<std::size_t>(s)].visible) {
        const glm::vec3& colour = substances[static_cast<std::size_t>(s)].colour;
        c = volume.has_intensity() ? (1.0f - label_fill) * c + label_fill * colour : 0.45f * colour;
      }
      // An outline pixel: its substance differs from a neighbour's (4-neighbourhood).
      if (s >= 0 && substances[static_cast<std::size_t>(s)].visible) {
        const bool edge = (x > 0 && f.substance[i - 1] != s) ||
                          (x + 1 < f.width && f.substance[i + 1] != s) ||
                          (y > 0 && f.substance[i - f.width] != s) ||
                          (y + 1 < f.height && f.substance[i + f.width] != s);
        if (edge) c = substances[static_cast<std::size_t>(s)].colour;
      }
      for (int k = 0; k < 3; ++k) {
        f.rgba[4 * i + k] =
            static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(c[k], 0.0f, 1.0f)));
      }
    }
  }
  return f;
}

}  // namespace bsr::vtk
