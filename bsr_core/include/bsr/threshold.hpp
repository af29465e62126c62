#pragma once
#include <cstddef>
#include <cstdint>

namespace bsr {

// Intensity-only input: substances by intensity thresholds.

// Otsu's threshold: the value that maximises the between-class variance of a 1024-bin
// histogram over [min, max]. Non-finite values are ignored. Throws bsr::Error when there are
// no finite values or they are all equal (no threshold separates anything).
double otsu_threshold(const float* values, std::size_t count);

// labels[i] = how many of the ascending thresholds are <= values[i] (0: background, below
// the first). Throws bsr::Error if the thresholds are not finite and strictly ascending, or
// there are none or more than 65535.
void threshold_labels(const float* values, std::size_t count, const double* thresholds,
                      std::size_t threshold_count, std::uint16_t* labels);

}  // namespace bsr
