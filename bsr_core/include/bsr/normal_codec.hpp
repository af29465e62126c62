#pragma once
#include <cstdint>

#include <glm/glm.hpp>

namespace bsr {

// 16-bit unit-normal encodings. Spherical is the paper's (one byte each for the polar and
// azimuthal angles); octahedral (8 + 8 bits on the unfolded octahedron) spreads its codes
// evenly over the sphere and has the smaller worst-case error, so it is the default.
enum class NormalEncoding : std::uint8_t { Octahedral, Spherical };

const char* to_string(NormalEncoding encoding);

// n must be finite; a zero vector encodes to the code of +z.
std::uint16_t encode_normal(const glm::dvec3& n, NormalEncoding encoding);
glm::vec3 decode_normal(std::uint16_t code, NormalEncoding encoding);

}  // namespace bsr
