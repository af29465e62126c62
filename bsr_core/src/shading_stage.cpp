// Stage 4: shading by eq. 8 into each substance's intensity buffer.
#include <cassert>
#include <cmath>

#include "bsr/shading.hpp"
#include "internal/normal_decode.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

void facing_table(const ViewTransform& vt, NormalEncoding encoding, std::vector<float>& out,
                  int threads) {
  const NormalDecoder decode(encoding);
  const glm::dvec3 fwd(vt.rotation[0][2], vt.rotation[1][2], vt.rotation[2][2]);
  const glm::vec3 forward(fwd);
  out.resize(65536);
  float* const table = out.data();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int code = 0; code < 65536; ++code) {
    // G flipped toward the viewer: G.S = |n . forward| (S points back toward the screen).
    table[code] = std::abs(glm::dot(decode(static_cast<std::uint16_t>(code)), forward));
  }
}

void shade_pixels(const SurfaceSet& set, const Substance& substance, const Light& light,
                  const ViewTransform& vt, const std::vector<float>& facing,
                  SubstanceBuffer& buffer, std::size_t begin, std::size_t end) {
  assert(facing.size() == 65536);
  assert(begin <= end && end <= buffer.key.size() && buffer.shade.size() == buffer.key.size());
  const float* const cos_of = facing.data();
  const double front = vt.front_mm;
  const std::uint64_t* keys = buffer.key.data();
  float* shade = buffer.shade.data();
  const std::uint16_t* codes = set.normal.data();
  for (std::size_t p = begin; p < end; ++p) {
    const std::uint64_t key = keys[p];
    if (key == kEmptyKey) continue;
    const auto index = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    const float cos_theta = cos_of[codes[index]];
    const float depth = from_ordered_bits(static_cast<std::uint32_t>(key >> 32));
    shade[p] = shade_eq8(substance, light, cos_theta, static_cast<double>(depth) - front);
  }
}

}  // namespace bsr::detail
