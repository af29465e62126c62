#include "phantom_scene.hpp"

namespace bsr::app {

PhantomScene make_phantom_scene(const std::array<std::int64_t, 3>& dims, const glm::dvec3& spacing,
                                const phantom::RasterOptions& options) {
  PhantomScene scene;
  scene.phantom = phantom::Phantom::head_for_grid(dims.data(), spacing);
  scene.volume =
      std::make_shared<const Volume>(scene.phantom.rasterise(dims.data(), spacing, options));
  scene.substances = scene.phantom.substances();
  return scene;
}

}  // namespace bsr::app
