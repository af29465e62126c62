#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "bsr/phantom.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"

namespace bsr::app {

// The built-in scene: the analytic head rasterised on a grid it fills.
struct PhantomScene {
  phantom::Phantom phantom;
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
};

inline constexpr std::array<std::int64_t, 3> kDefaultPhantomDims{180, 220, 200};

PhantomScene make_phantom_scene(const std::array<std::int64_t, 3>& dims, const glm::dvec3& spacing,
                                const phantom::RasterOptions& options = {});

}  // namespace bsr::app
