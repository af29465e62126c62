// Stage 4: shading by eq. 8 into each substance's intensity buffer.
#include <cassert>
#include <cmath>

#include "bsr/shading.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

void shade_pixels(const SurfaceSet& set, const Substance& substance, const Light& light,
                  const ViewTransform& vt, SubstanceBuffer& buffer, std::size_t begin,
                  std::size_t end) {
  assert(begin <= end && end <= buffer.key.size() && buffer.shade.size() == buffer.key.size());
  assert(set.unit_normal.size() == set.size());
  const glm::vec3 forward = view_forward(vt);
  const double front = vt.front_mm;
  const std::uint64_t* keys = buffer.key.data();
  float* shade = buffer.shade.data();
  const glm::vec3* normals = set.unit_normal.data();
  const Eq8 eq8(substance, light);
  for (std::size_t p = begin; p < end; ++p) {
    const std::uint64_t key = keys[p];
    if (key == kEmptyKey) continue;
    const auto index = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    const float cos_theta = facing_of(normals[index], forward);
    const float depth = from_ordered_bits(static_cast<std::uint32_t>(key >> 32));
    shade[p] = eq8(cos_theta, static_cast<double>(depth) - front);
  }
}

}  // namespace bsr::detail
