// More than 255 substances: 16-bit labels end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "bsr/error.hpp"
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

// Balls of radius 4 voxels in 12-voxel cells of a 3x3x3 lattice; ball b carries label
// 1 + b % labels. The balls never touch, so every label count has the same surface voxels.
// With `intensity`, each ball is a smooth bump (partial-volume like), so both normal paths run.
std::shared_ptr<const Volume> balls(int labels, bool intensity) {
  auto v = std::make_shared<Volume>();
  for (int a = 0; a < 3; ++a) v->dims[a] = 36;
  v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 0);
  if (intensity) v->intensity.assign(v->labels.size(), 0.0f);
  for (int b = 0; b < 27; ++b) {
    const int cx = (b % 3) * 12 + 6, cy = (b / 3 % 3) * 12 + 6, cz = (b / 9) * 12 + 6;
    for (int z = 0; z < 36; ++z) {
      for (int y = 0; y < 36; ++y) {
        for (int x = 0; x < 36; ++x) {
          const double d =
              std::sqrt(double((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)));
          const auto i = static_cast<std::size_t>(x + 36 * (y + 36 * z));
          if (d > 5.9) continue;  // inside the ball's own cell
          if (d <= 4.0) v->labels[i] = static_cast<std::uint16_t>(1 + b % labels);
          if (intensity) v->intensity[i] = static_cast<float>(std::clamp(4.5 - d, 0.0, 1.0));
        }
      }
    }
  }
  return v;
}

std::vector<Substance> named(int labels) {
  std::vector<Substance> subs(static_cast<std::size_t>(labels));
  for (int i = 0; i < labels; ++i) {
    // Appended rather than "s" + to_string(): GCC 12's -Wrestrict misreads the inlined
    // operator+ (a false positive of that compiler).
    std::string name = "s";
    name += std::to_string(i + 1);
    subs[static_cast<std::size_t>(i)].name = std::move(name);
    subs[static_cast<std::size_t>(i)].label = static_cast<std::uint16_t>(i + 1);
  }
  return subs;
}

// Stage 1 sorts every substance's voxels in one pass whatever the substance count (the
// benchmark BM_SurfaceDeterminationLabels times it): the partition into labels and the
// thread count change no surface voxel and no stored normal.
TEST(ManySubstances, ThePartitionIntoLabelsChangesNoSurfaceVoxelOrNormal) {
  for (bool intensity : {false, true}) {
    SCOPED_TRACE(intensity ? "with intensity" : "label-only");
    RendererOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const auto v3 = balls(3, intensity), v27 = balls(27, intensity);
    const Renderer a(v3, named(3), one), b(v27, named(27), three);
    std::size_t na = 0, nb = 0;
    for (std::size_t s = 0; s < 3; ++s) na += a.surface_voxel_count(s);
    for (std::size_t s = 0; s < 27; ++s) nb += b.surface_voxel_count(s);
    EXPECT_EQ(na, nb);
    EXPECT_GT(na, 27u * 100u);  // a radius-4 ball has a few hundred surface voxels
    std::size_t compared = 0;
    for (std::int64_t i = 0; i < v3->voxel_count(); ++i) {
      const std::uint16_t l3 = v3->labels[static_cast<std::size_t>(i)];
      if (l3 == 0) continue;
      const std::uint16_t l27 = v27->labels[static_cast<std::size_t>(i)];
      std::optional<glm::vec3> n3, n27;
      try {
        n3 = a.stored_normal(l3 - 1u, i);
      } catch (const Error&) {
      }
      try {
        n27 = b.stored_normal(l27 - 1u, i);
      } catch (const Error&) {
      }
      ASSERT_EQ(n3.has_value(), n27.has_value()) << "voxel " << i;
      if (!n3) continue;
      ASSERT_EQ(n3->x, n27->x) << "voxel " << i;
      ASSERT_EQ(n3->y, n27->y) << "voxel " << i;
      ASSERT_EQ(n3->z, n27->z) << "voxel " << i;
      ++compared;
    }
    EXPECT_EQ(compared, na);
  }
}

}  // namespace
}  // namespace bsr::test
