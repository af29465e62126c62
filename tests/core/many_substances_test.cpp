// More than 255 substances: 16-bit labels end to end.
#include <gtest/gtest.h>

#include <set>

#include "scene.hpp"

namespace bsr::test {
namespace {

TEST(ManySubstances, FourThousandLabelsRenderAndAreTellable) {
  // 4000 cubes of 3x3x3 voxels, each its own label, on a 20 x 20 x 10 lattice.
  const int nx = 20 * 4, ny = 20 * 4, nz = 10 * 4;
  Volume v;
  v.dims[0] = nx;
  v.dims[1] = ny;
  v.dims[2] = nz;
  v.labels.assign(static_cast<std::size_t>(nx * ny * nz), 0);
  std::vector<Substance> subs;
  for (int c = 0; c < 4000; ++c) {
    const int cx = c % 20, cy = (c / 20) % 20, cz = c / 400;
    const auto label = static_cast<std::uint16_t>(c + 1);
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
          const int x = cx * 4 + i, y = cy * 4 + j, z = cz * 4 + k;
          v.labels[static_cast<std::size_t>(x + nx * (y + ny * z))] = label;
        }
      }
    }
    Substance s;
    s.name = "cube" + std::to_string(c);
    s.label = label;
    s.colour = glm::vec3(static_cast<float>(c % 7) / 7.0f, static_cast<float>(c % 11) / 11.0f,
                         static_cast<float>(c % 13) / 13.0f);
    subs.push_back(s);
  }
  Renderer r(std::make_shared<const Volume>(v), subs);
  // Looking down the z axis from above: the top layer (labels 3601..4000) is in front.
  View view = View::anterior(160, 160, 0.5).orbited(0, 90);
  r.set_view(view);
  const Frame& f = r.render();
  std::set<int> seen;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) {
    if (f.substance[p] < 0) continue;
    seen.insert(f.substance[p]);
    // The substance named under the pixel owns the voxel named under it.
    ASSERT_EQ(v.labels[static_cast<std::size_t>(f.voxel[p])], subs[f.substance[p]].label);
  }
  EXPECT_EQ(seen.size(), 400u);
  EXPECT_GE(*seen.begin(), 3600);
  EXPECT_EQ(r.surface_voxel_count(3999), 26u);  // all of a 3^3 cube but its centre
  EXPECT_EQ(r.stats()[Stage::Projection].runs, 4000u);
}

}  // namespace
}  // namespace bsr::test
