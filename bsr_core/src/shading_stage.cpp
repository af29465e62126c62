// Stage 4: shading by eq. 8 into each substance's intensity buffer.
#include <cassert>
#include <cmath>

#include "bsr/shading.hpp"
#include "internal/normal_decode.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

void shade_buffer(const SurfaceSet& set, const Substance& substance, const Light& light,
                  const ViewTransform& vt, NormalEncoding encoding, SubstanceBuffer& buffer,
                  int threads) {
  const NormalDecoder decode(encoding);
  const auto area = static_cast<std::int64_t>(buffer.key.size());
  const glm::dvec3 fwd(vt.rotation[0][2], vt.rotation[1][2], vt.rotation[2][2]);
  const glm::vec3 forward(fwd);
  const double front = vt.front_mm;
  const std::uint64_t* keys = buffer.key.data();
  float* shade = buffer.shade.data();
  const std::uint16_t* codes = set.normal.data();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t p = 0; p < area; ++p) {
    const std::uint64_t key = keys[p];
    if (key == kEmptyKey) continue;
    const auto index = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    const glm::vec3 n = decode(codes[index]);
    // G flipped toward the viewer: G.S = |n . forward| (S points back toward the screen).
    const float cos_theta = std::abs(glm::dot(n, forward));
    const float depth = from_ordered_bits(static_cast<std::uint32_t>(key >> 32));
    shade[p] = shade_eq8(substance, light, cos_theta, static_cast<double>(depth) - front);
  }
}

}  // namespace bsr::detail
