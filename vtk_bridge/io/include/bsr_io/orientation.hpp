#pragma once
#include <string>

#include <glm/glm.hpp>

namespace bsr::io {

// The anatomical letter (L, R, P, A, S, I) a world LPS direction points toward most: +x is
// the patient's left, +y posterior, +z superior.
char anatomical_letter(const glm::dvec3& lps_direction);

// The letters of the index axes i, j, k (columns of a direction matrix), e.g. "LPS" for an
// LPS-aligned grid and "RAS" for one stored the NIfTI way.
std::string axis_letters(const glm::dmat3& direction);

// The largest angle (degrees) between an index axis and the world axis it points toward
// most: 0 for an axis-aligned grid.
double obliquity_deg(const glm::dmat3& direction);

}  // namespace bsr::io
