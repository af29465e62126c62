#pragma once
#include "internal/substance_buffer.hpp"
#include "internal/view_transform.hpp"

namespace bsr::detail {

// Refills the pixels of one substance's buffer that the Surface footprint's trim left empty
// inside its silhouette, from the drops its bands recorded (trim_refill.cpp gives the rule).
void refill_enclosed_trims(const ViewTransform& vt, SubstanceBuffer& buffer);

}  // namespace bsr::detail
