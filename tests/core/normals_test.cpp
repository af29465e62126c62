// Stage 1 normals: exact operators on a ramp, the two 16-bit encodings, degenerate input.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "bsr/gradient.hpp"
#include "bsr/normal_codec.hpp"
#include "scene.hpp"

namespace bsr::test {
namespace {

// The process's peak resident memory in MiB. CTest runs each test in a process of its own
// (gtest_discover_tests), so the growth over a test is the test's own.
double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// I = a . (S ijk - centre): kept small near the centre so float storage of I does not
// limit the check of the operators' scaling.
Volume ramp(const glm::dvec3& spacing, const glm::dvec3& a, std::int64_t n) {
  Volume v;
  v.dims[0] = v.dims[1] = v.dims[2] = n;
  v.spacing = spacing;
  v.labels.assign(static_cast<std::size_t>(n * n * n), 1);
  v.intensity.resize(v.labels.size());
  const double c = 0.5 * static_cast<double>(n - 1);
  for (std::int64_t k = 0; k < n; ++k) {
    for (std::int64_t j = 0; j < n; ++j) {
      for (std::int64_t i = 0; i < n; ++i) {
        const glm::dvec3 p = spacing * (glm::dvec3(i, j, k) - c);
        v.intensity[static_cast<std::size_t>(i + n * (j + n * k))] =
            static_cast<float>(glm::dot(a, p));
      }
    }
  }
  return v;
}

TEST(Normals, EveryOperatorIsExactOnARampForAnySpacing) {
  const glm::dvec3 a = glm::normalize(glm::dvec3(0.3, -0.5, 0.8)) * 4.0;
  const std::int64_t n = 9;
  for (const glm::dvec3 spacing : {glm::dvec3(1, 1, 1), glm::dvec3(0.9, 0.9, 4.5),
                                   glm::dvec3(1, 1, 2.5), glm::dvec3(0.7, 1.3, 3.1)}) {
    const Volume v = ramp(spacing, a, n);
    for (auto ch : {SurfaceCharacter::Rough, SurfaceCharacter::Normal, SurfaceCharacter::Smooth}) {
      double worst = 0.0;
      for (std::int64_t k = 2; k < n - 2; ++k) {
        for (std::int64_t j = 2; j < n - 2; ++j) {
          for (std::int64_t i = 2; i < n - 2; ++i) {
            const glm::dvec3 g = intensity_gradient(v, i, j, k, ch);
            worst = std::max(worst, angle_deg(glm::vec3(g), glm::vec3(a)));
            // Magnitude exact too, not only direction.
            EXPECT_NEAR(glm::length(g), glm::length(a), 1e-4 * glm::length(a));
          }
        }
      }
      std::printf("ramp spacing %.1f/%.1f/%.1f %-6s: max direction error %.2e deg\n", spacing.x,
                  spacing.y, spacing.z, to_string(ch), worst);
      EXPECT_LT(worst, 1e-4) << to_string(ch);
    }
  }
}

TEST(Normals, SixteenBitEncodingsErrors) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  double mean[2] = {0, 0}, worst[2] = {0, 0};
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    for (int e = 0; e < 2; ++e) {
      const auto enc = static_cast<NormalEncoding>(e);
      const double err = angle_deg(decode_normal(encode_normal(n, enc), enc), glm::vec3(n));
      mean[e] += err / count;
      worst[e] = std::max(worst[e], err);
    }
  }
  std::printf("octahedral 8+8: mean %.3f max %.3f deg; spherical 8+8: mean %.3f max %.3f deg\n",
              mean[0], worst[0], mean[1], worst[1]);
  // The default must be the better of the two, both on average and at worst.
  EXPECT_LT(mean[0], mean[1]);
  EXPECT_LT(worst[0], worst[1]);
  // Measured here: octahedral mean 0.31, max 0.63 deg; spherical mean 0.35, max 0.78 deg.
  EXPECT_LT(worst[0], 0.7);
  EXPECT_LT(worst[1], 0.9);
  // Unit vectors along the axes survive exactly enough for flat faces.
  for (const glm::dvec3 axis : {glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1)}) {
    EXPECT_LT(angle_deg(decode_normal(encode_normal(axis, NormalEncoding::Octahedral),
                                      NormalEncoding::Octahedral),
                        glm::vec3(axis)),
              0.5);
  }
}

// Where the intensity is flat the gradient is zero, and surface_stage.cpp falls back to the
// substance's mask: the normals must then be the label-only volume's, bit for bit, and point
// out of each face of the cube (without the fallback every one would be the same vector).
TEST(Normals, ConstantIntensityFallsBackToTheMask) {
  Volume v;
  // A 14^3 cube in a 20^3 grid: its face centres lie farther from its edges than the mask
  // operator reaches (GradientKernel::for_mask, 3.75 voxels), so their true normal is the
  // face's axis.
  constexpr int kN = 20, kLo = 3, kHi = 17;
  v.dims[0] = v.dims[1] = v.dims[2] = kN;
  v.labels.assign(kN * kN * kN, 0);
  for (int k = kLo; k < kHi; ++k) {
    for (int j = kLo; j < kHi; ++j) {
      for (int i = kLo; i < kHi; ++i) v.labels[static_cast<std::size_t>(i + kN * (j + kN * k))] = 1;
    }
  }
  Volume flat = v;
  flat.intensity.assign(v.labels.size(), 100.0f);  // zero gradient everywhere
  flat.intensity_type = ScalarType::Float32;
  Substance s;
  s.name = "cube";
  s.label = 1;
  RendererOptions opt;
  opt.output_normals = true;
  Renderer with_flat(std::make_shared<const Volume>(flat), {s}, opt);
  Renderer label_only(std::make_shared<const Volume>(v), {s}, opt);
  ASSERT_EQ(with_flat.surface_voxel_count(0), label_only.surface_voxel_count(0));
  // Every surface voxel of the cube: its shell, 14^3 - 12^3 voxels.
  int compared = 0, face_centres = 0;
  const int last = kHi - 1;
  for (int k = kLo; k < kHi; ++k) {
    for (int j = kLo; j < kHi; ++j) {
      for (int i = kLo; i < kHi; ++i) {
        const bool shell = i == kLo || i == last || j == kLo || j == last || k == kLo || k == last;
        if (!shell) continue;
        const std::int64_t voxel = i + kN * (j + kN * k);
        const glm::vec3 a = with_flat.stored_normal(0, voxel);
        const glm::vec3 b = label_only.stored_normal(0, voxel);
        ASSERT_TRUE(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z));
        EXPECT_EQ(a, b) << "voxel " << i << "," << j << "," << k;
        ++compared;
        // The four middle voxels of each face: the face's outward axis.
        const int on_x = (i == kLo || i == last) ? 1 : 0, on_y = (j == kLo || j == last) ? 1 : 0,
                  on_z = (k == kLo || k == last) ? 1 : 0;
        if (on_x + on_y + on_z != 1) continue;
        const auto mid = [](int c) { return c == 9 || c == 10; };
        if ((on_x && !(mid(j) && mid(k))) || (on_y && !(mid(i) && mid(k))) ||
            (on_z && !(mid(i) && mid(j)))) {
          continue;
        }
        const glm::vec3 axis(on_x ? (i == kLo ? -1.0f : 1.0f) : 0.0f,
                             on_y ? (j == kLo ? -1.0f : 1.0f) : 0.0f,
                             on_z ? (k == kLo ? -1.0f : 1.0f) : 0.0f);
        // Octahedral 16-bit codes are good to about 0.5 degree.
        EXPECT_LT(angle_deg(a, axis), 1.0) << "voxel " << i << "," << j << "," << k;
        ++face_centres;
      }
    }
  }
  EXPECT_EQ(compared, 14 * 14 * 14 - 12 * 12 * 12);
  EXPECT_EQ(face_centres, 6 * 4);
}

// An nx x nx x nz grid of background with float intensities 0.
Volume empty_grid(int nx, int nz, const glm::dvec3& spacing) {
  Volume v;
  v.dims[0] = v.dims[1] = nx;
  v.dims[2] = nz;
  v.spacing = spacing;
  const auto count = static_cast<std::size_t>(nx * nx * nz);
  v.labels.assign(count, 0);
  v.intensity.assign(count, 0.0f);
  v.intensity_type = ScalarType::Float32;
  return v;
}

// The mean and the 95th percentile of angle errors (sorts them).
std::pair<double, double> mean_and_95th(std::vector<double>& errors) {
  std::sort(errors.begin(), errors.end());
  double sum = 0.0;
  for (const double e : errors) sum += e;
  return {sum / static_cast<double>(errors.size()), errors[errors.size() * 95 / 100]};
}

// Thick slices (1/1/5 and 1/1/8 mm): on a planar boundary box-sampled as a partial-volume
// image (each voxel the fraction of its box inside, 6^3 sub-samples), every surface voxel away
// from the grid's border gets the plane's normal within the stress suite's bounds (mean under
// 3 degrees, 95th percentile under 7). A 3x3x3 stencil alone cannot: its z difference spans
// two slices across a ramp narrower than that (ZH 3x3x3 alone: 7.7 / 18.5 degrees at z/x 5
// and 12.2 / 25.8 at z/x 8 here, measured with the fit switched off); the ramp fit of
// surface_stage.cpp can.
TEST(Normals, ThickSlicesFollowABoxSampledPlane) {
  constexpr int kNx = 23, kNz = 9, kSub = 6, kPlanes = 24;
  for (const double ratio : {5.0, 8.0}) {
    const glm::dvec3 spacing(1.0, 1.0, ratio);
    std::mt19937_64 rng(static_cast<std::uint64_t>(ratio * 10));
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<double> errors;
    for (int p = 0; p < kPlanes; ++p) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      Volume v = empty_grid(kNx, kNz, spacing);
      const glm::dvec3 centre = v.index_to_world(glm::dvec3(kNx / 2, kNx / 2, kNz / 2));
      // Through the centre voxel's box: offset within its half-extent along n.
      const double d = u(rng) * glm::dot(glm::abs(n), spacing);
      for (int k = 0; k < kNz; ++k) {
        for (int j = 0; j < kNx; ++j) {
          for (int i = 0; i < kNx; ++i) {
            int inside = 0;
            for (int c = 0; c < kSub; ++c) {
              for (int b = 0; b < kSub; ++b) {
                for (int a = 0; a < kSub; ++a) {
                  const glm::dvec3 idx(i + (a + 0.5) / kSub - 0.5, j + (b + 0.5) / kSub - 0.5,
                                       k + (c + 0.5) / kSub - 0.5);
                  inside += glm::dot(n, v.index_to_world(idx) - centre) < d ? 1 : 0;
                }
              }
            }
            const std::size_t at = static_cast<std::size_t>(i + kNx * (j + kNx * k));
            const double f = static_cast<double>(inside) / (kSub * kSub * kSub);
            v.intensity[at] = static_cast<float>(f);
            v.labels[at] = f >= 0.5 ? 1 : 0;
          }
        }
      }
      Substance s;
      s.name = "half-space";
      s.label = 1;
      const auto vol = std::make_shared<const Volume>(v);
      Renderer r(vol, {s});
      const auto label = [&](int i, int j, int k) {
        return v.labels[static_cast<std::size_t>(i + kNx * (j + kNx * k))];
      };
      // Surface voxels (a 26-neighbour outside) at least 5 voxels in plane and 2 slices from
      // the border, beyond the fit's reach at z/x 8.
      for (int k = 2; k < kNz - 2; ++k) {
        for (int j = 5; j < kNx - 5; ++j) {
          for (int i = 5; i < kNx - 5; ++i) {
            if (label(i, j, k) != 1) continue;
            bool surface = false;
            for (int c = -1; c <= 1; ++c) {
              for (int b = -1; b <= 1; ++b) {
                for (int a = -1; a <= 1; ++a) surface = surface || label(i + a, j + b, k + c) == 0;
              }
            }
            if (!surface) continue;
            const glm::vec3 got = r.stored_normal(0, i + kNx * (j + kNx * k));
            errors.push_back(angle_deg(got, glm::vec3(n)));
          }
        }
      }
    }
    ASSERT_GT(errors.size(), 500u);
    const auto [mean, p95] = mean_and_95th(errors);
    std::printf("z/x %.0f: %zu surface voxels, normal error mean %.2f, 95th %.2f deg\n", ratio,
                errors.size(), mean, p95);
    EXPECT_LT(mean, 3.0) << "z/x " << ratio;
    EXPECT_LT(p95, 7.0) << "z/x " << ratio;
  }
}

// Thick slices over a layer thinner than a slice (the head's skin at its crown: 3 mm over the
// skull, in 5 mm slices): a sheet of substance S 0.6 slices thick (3 mm at z/x 5), tilted up
// to 40 degrees from the slices, with air on one side and a third material T on the other,
// box-sampled as a partial-volume image (each voxel the mixture its box holds, labelled by
// majority), and a block of S elsewhere that gives S its own intensity. The S voxels that
// face the air, away from the border and the block, must follow the sheet. Most of them are
// the layer's only slice and face T too, so the normal's line is compared (shading turns it
// toward the viewer). The ramp fit counts T's samples as a plateau on their own side
// (surface_stage.cpp, fitted_normal). Measured on 2026-12-23, mean / 95th percentile:
// z/x 5 6.91 / 21.8 degrees, z/x 8 9.38 / 27.3; with T's samples counted by value, as before,
// 18.5 / 56.3 and 32.0 / 76.6 (the third-material branch of fitted_normal disabled by a local
// edit). The bounds are those figures with margin, so that the old behaviour fails. The stress
// suite's bounds (3 / 7) are met on the head phantom (`bsr-bench stress`) but not here: where the
// layer lies inside one slice, moving its outer face moves air against T, not against S, so the
// in-plane contrast is T's and the two-material fit reads the tilt short.
TEST(Normals, ThickSlicesFollowALayerThinnerThanASlice) {
  constexpr int kNx = 27, kNz = 11, kSub = 6, kSheets = 24;
  constexpr double kLayer = 0.6, kAir = 0.0, kSheet = 520.0, kThird = 140.0;
  for (const double ratio : {5.0, 8.0}) {
    const glm::dvec3 spacing(1.0, 1.0, ratio);
    const double thickness = kLayer * ratio;  // 3 mm at z/x 5
    std::mt19937_64 rng(static_cast<std::uint64_t>(ratio * 17));
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<double> errors;
    for (int p = 0; p < kSheets; ++p) {
      // Sheets within 40 degrees of the slices' plane, where 3 mm is thinner than a slice.
      glm::dvec3 n;
      do {
        n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      } while (std::abs(n.z) < std::cos(40.0 * 3.14159265358979 / 180.0));
      Volume v = empty_grid(kNx, kNz, spacing);
      const glm::dvec3 centre = v.index_to_world(glm::dvec3(kNx / 2, kNx / 2, kNz / 2));
      // The sheet's outer face passes through the centre voxel's box; air lies along +n.
      const double d = u(rng) * glm::dot(glm::abs(n), spacing);
      // S's block: the grid's first 6 x 6 columns, every slice.
      const auto in_block = [](int i, int j) { return i < 6 && j < 6; };
      for (int k = 0; k < kNz; ++k) {
        for (int j = 0; j < kNx; ++j) {
          for (int i = 0; i < kNx; ++i) {
            const std::size_t at = static_cast<std::size_t>(i + kNx * (j + kNx * k));
            if (in_block(i, j)) {
              v.labels[at] = 1;
              v.intensity[at] = static_cast<float>(kSheet);
              continue;
            }
            int held[3] = {0, 0, 0};  // air, S, T
            for (int c = 0; c < kSub; ++c) {
              for (int b = 0; b < kSub; ++b) {
                for (int a = 0; a < kSub; ++a) {
                  const glm::dvec3 idx(i + (a + 0.5) / kSub - 0.5, j + (b + 0.5) / kSub - 0.5,
                                       k + (c + 0.5) / kSub - 0.5);
                  const double s = glm::dot(n, v.index_to_world(idx) - centre) - d;
                  ++held[s > 0.0 ? 0 : (s > -thickness ? 1 : 2)];
                }
              }
            }
            const double all = kSub * kSub * kSub;
            v.intensity[at] =
                static_cast<float>((held[0] * kAir + held[1] * kSheet + held[2] * kThird) / all);
            const int most = static_cast<int>(std::max_element(held, held + 3) - held);
            v.labels[at] = static_cast<std::uint16_t>(most);
          }
        }
      }
      Substance sheet, third;
      sheet.name = "sheet";
      sheet.label = 1;
      third.name = "third";
      third.label = 2;
      const auto vol = std::make_shared<const Volume>(v);
      Renderer r(vol, {sheet, third});
      const auto label = [&](int i, int j, int k) {
        return v.labels[static_cast<std::size_t>(i + kNx * (j + kNx * k))];
      };
      // S's surface voxels with an air face neighbour, 5 voxels in plane from the border and
      // from the block and 2 slices from the border, beyond the fit's reach at z/x 8.
      for (int k = 2; k < kNz - 2; ++k) {
        for (int j = 5; j < kNx - 5; ++j) {
          for (int i = 5; i < kNx - 5; ++i) {
            if (label(i, j, k) != 1 || (i < 11 && j < 11)) continue;
            int faces[3] = {0, 0, 0};  // face neighbours of air, S, T
            ++faces[label(i - 1, j, k)];
            ++faces[label(i + 1, j, k)];
            ++faces[label(i, j - 1, k)];
            ++faces[label(i, j + 1, k)];
            ++faces[label(i, j, k - 1)];
            ++faces[label(i, j, k + 1)];
            if (faces[0] == 0) continue;
            // Such a voxel faces both sides where it is the layer's only slice; shading turns
            // the normal toward the viewer (bsr_core/src/shading_stage.cpp), so its line is
            // what counts.
            const glm::vec3 got = r.stored_normal(0, i + kNx * (j + kNx * k));
            const double e = angle_deg(got, glm::vec3(n));
            errors.push_back(std::min(e, 180.0 - e));
          }
        }
      }
    }
    ASSERT_GT(errors.size(), 500u);
    const auto [mean, p95] = mean_and_95th(errors);
    std::printf(
        "z/x %.0f, %.1f mm layer over a third material: %zu voxels, normal error mean %.2f, "
        "95th %.2f deg\n",
        ratio, thickness, errors.size(), mean, p95);
    EXPECT_LT(mean, ratio == 5.0 ? 9.0 : 12.0) << "z/x " << ratio;
    EXPECT_LT(p95, ratio == 5.0 ? 28.0 : 35.0) << "z/x " << ratio;
  }
}

// A wall thinner than a slice with one material on both sides: the thin shell of the silhouette
// test (40/36 mm, box-sampled, silhouette_test.cpp) at 1/1/5, label-only and with intensity.
// Near its poles the wall lies in one slice, a layer one voxel thick with the hollow below and
// the air above, and every gradient across it cancels. Its voxels must still show the face
// they are nearer (its outward normal: the sphere's outward at the outer face, inward at the
// inner), in sense as well as line, since the splat's rim test keeps the side of the plane
// the normal points away from. Measured on 2026-12-25 (mean error, share more than 90 degrees
// off): 33.1 degrees and 17.2 % label-only and with intensity alike, since the sheet's normal
// (layer_normal in sheet_normal.cpp) reads the labels alone; with the gradient's normal, as
// before it, 42.7 and 6.7 % label-only, 73.6 and 46.2 % with intensity. The bound is the
// figure with kLayerMargin, so that either old figure fails. Its sense is the side of the
// sheet's middle the voxel lies on, wrong on more label-only voxels than the mask gradient's
// was (which took the silhouette bias to -0.073 mm label-only but 0.318 with intensity,
// Silhouettes.FollowTheSubVoxelSurface), so the share is printed and not bounded: the
// silhouettes, which the sense decides, are bounded there.
TEST(Normals, AOneVoxelLayerShowsTheFaceItIsNearer) {
  const Ellipsoid shell{glm::dvec3(40.0), 36.0};
  for (const bool with_intensity : {false, true}) {
    const auto v = box_sampled(shell, glm::dvec3(1.0, 1.0, 5.0), with_intensity, 12.0);
    Substance s;
    s.name = "shell";
    s.label = 1;
    Renderer r(v, {s});
    const std::int64_t nx = v->dims[0], ny = v->dims[1], nz = v->dims[2];
    const auto label = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return v->labels[static_cast<std::size_t>(i + nx * (j + ny * k))];
    };
    double sum = 0.0;
    int count = 0, reversed = 0;
    for (std::int64_t k = 1; k + 1 < nz; ++k) {
      for (std::int64_t j = 1; j + 1 < ny; ++j) {
        for (std::int64_t i = 1; i + 1 < nx; ++i) {
          if (label(i, j, k) != 1 || label(i, j, k - 1) != 0 || label(i, j, k + 1) != 0) continue;
          const glm::dvec3 c = v->index_to_world(glm::dvec3(i, j, k));
          const double radius = glm::length(c);
          const glm::dvec3 truth =
              std::abs(radius - 40.0) < std::abs(radius - 36.0) ? c / radius : -c / radius;
          const double e = angle_deg(r.stored_normal(0, i + nx * (j + ny * k)), glm::vec3(truth));
          sum += e;
          ++count;
          if (e > 90.0) ++reversed;
        }
      }
    }
    ASSERT_GT(count, 500);
    const double mean = sum / count, share = static_cast<double>(reversed) / count;
    std::printf(
        "thin shell at 1/1/5 %s: %d one-voxel layer voxels, normal error mean %.1f deg, "
        "%.1f %% reversed\n",
        with_intensity ? "with intensity" : "label-only", count, mean, 100.0 * share);
    constexpr double kMeasuredMeanDeg = 33.1, kLayerMargin = 1.1;
    EXPECT_LT(mean, kLayerMargin * kMeasuredMeanDeg)
        << (with_intensity ? "with intensity" : "label-only");
  }
}

// After a change of one substance's surface character, the frame must be the bits of a
// renderer built with that character from the start: the normals are recomputed and, since
// the Surface footprint splats by them, that substance is splatted again (renderer.cpp). On
// thick slices this also covers the ramp fit's per-label interior means, which the renderer
// computes once per volume and keeps (compute_normals).
TEST(Normals, ACharacterChangeMatchesAFreshRenderer) {
  for (const double z : {1.0, 5.0}) {
    const Scene scene = make_scene(72, 88, static_cast<std::int64_t>(80 / z), glm::dvec3(1, 1, z));
    RendererOptions opt;
    opt.output_normals = true;
    Renderer changed(scene.volume, scene.substances, opt);
    const View view = View::anterior(128, 128, 2.0 * scene.volume->bounding_radius_mm() / 128)
                          .orbited(30.0, 20.0);
    changed.set_view(view);
    changed.render();
    std::vector<Substance> smooth = scene.substances;
    smooth[0].character = SurfaceCharacter::Smooth;
    changed.set_substance(0, smooth[0]);
    Renderer fresh(scene.volume, smooth, opt);
    fresh.set_view(view);
    const Frame& a = changed.render();
    const Frame& b = fresh.render();
    ASSERT_EQ(a.pixel_count(), b.pixel_count());
    std::size_t covered = 0, differ = 0;
    for (std::size_t p = 0; p < a.pixel_count(); ++p) {
      covered += a.substance[p] >= 0 ? 1 : 0;
      differ += a.normal[p] != b.normal[p] || a.substance[p] != b.substance[p] ||
                        a.depth_mm[p] != b.depth_mm[p]
                    ? 1
                    : 0;
    }
    EXPECT_GT(covered, 2000u) << "1/1/" << z;
    EXPECT_EQ(differ, 0u) << "1/1/" << z;
    EXPECT_TRUE(a.rgba == b.rgba) << "1/1/" << z;
  }
}

// The mean angle between BSR's and the truth's normals where both show the same substance,
// on the label-only phantom seen from 20/10 degrees at 128x128.
double label_only_normal_error(const std::int64_t dims[3], const glm::dvec3& spacing) {
  phantom::RasterOptions ro;
  ro.with_intensity = false;
  const Scene scene = make_scene(dims[0], dims[1], dims[2], spacing, ro);
  const auto& sub = scene.substances;
  RendererOptions opt;
  opt.output_normals = true;
  Renderer r(scene.volume, sub, opt);
  const View view = View::anterior(128, 128, spacing.x).orbited(20, 10);
  r.set_view(view);
  const Frame& f = r.render();
  const phantom::Truth truth = scene.phantom.trace(*scene.volume, sub, view, Light{}, std::nullopt);
  double sum = 0.0;
  int n = 0;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) {
    if (f.substance[p] < 0 || f.substance[p] != truth.substance[p]) continue;
    sum += angle_deg(f.normal[p], truth.normal[p]);
    ++n;
  }
  EXPECT_GT(n, 1000);
  return n > 0 ? sum / n : 180.0;
}

// A layer one slice thick, label-only, with air above and another substance below: the
// substance's own mask falls off on both sides, so its gradient, which orients the normals of
// the other cases, vanishes there. The normal must still point out of the substance toward
// the material it faces (the air, outside_label in surface_stage.cpp), since the splat's trim
// keeps the pixels on the plane's inner side (splat_stage.cpp).
TEST(Normals, AOneSliceLabelLayerPointsTowardWhatItFaces) {
  for (const double dz : {1.0, 5.0}) {
    Volume v;
    constexpr int kN = 24, kNz = 12, kLayer = 6;
    v.dims[0] = v.dims[1] = kN;
    v.dims[2] = kNz;
    v.spacing = glm::dvec3(1.0, 1.0, dz);
    v.labels.assign(static_cast<std::size_t>(kN * kN * kNz), 0);
    for (int k = 2; k <= kLayer; ++k) {
      for (int j = 2; j < kN - 2; ++j) {
        for (int i = 2; i < kN - 2; ++i) {
          v.labels[static_cast<std::size_t>(i + kN * (j + kN * k))] = k == kLayer ? 1 : 2;
        }
      }
    }
    Substance layer;
    layer.name = "layer";
    layer.label = 1;
    Substance below;
    below.name = "below";
    below.label = 2;
    Renderer r(std::make_shared<const Volume>(v), {layer, below});
    int checked = 0, outward = 0;
    for (int j = 8; j < 16; ++j) {
      for (int i = 8; i < 16; ++i) {
        const glm::vec3 n = r.stored_normal(0, i + kN * (j + kN * kLayer));
        ++checked;
        outward += n.z > 0.9f ? 1 : 0;
      }
    }
    std::printf("one-slice layer at 1/1/%g: %d of %d normals point to the air\n", dz, outward,
                checked);
    EXPECT_EQ(outward, checked) << "1/1/" << dz;
  }
}

TEST(Normals, LabelOnlyVolumesGetSmoothMaskNormals) {
  // The Gaussian mask operator (GradientKernel::for_mask) of "not the material the voxel
  // faces" (surface_stage.cpp). The accuracy issue's bounds, 3 degrees at 1/1/1 and 6 at
  // 1/1/5. Measured on 2026-12-25: 2.01 and 4.52, where the pixels' winners move with the
  // label-only offsets (their block 5x5x5 on isotropic grids, not 3x3x3) and a one-voxel layer
  // shades by its sheet's normal; on 2026-12-24: 1.86 and 4.35 (4.31 before a one-slice layer's
  // normals were oriented by the faced material, 4.08 when first measured, on 12-23); with the
  // substance's own mask, as before, 2.84 and 8.61, the 3 mm skin at the crown, a single 5 mm
  // slice, taking its normals in the slice plane; with the 5x5x5 Zucker-Hummel operator before
  // that, 5.43 and 14.21 (2.7 at 1/1/1 from intensities).
  const std::int64_t iso[3] = {96, 112, 104}, thick[3] = {96, 112, 21};
  const double e1 = label_only_normal_error(iso, glm::dvec3(1.0));
  const double e5 = label_only_normal_error(thick, glm::dvec3(1.0, 1.0, 5.0));
  std::printf(
      "label-only normals (Gaussian mask operator): mean error %.2f deg at 1/1/1, %.2f at 1/1/5\n",
      e1, e5);
  EXPECT_LT(e1, 3.0);
  EXPECT_LT(e5, 6.0);
}

// The mask operator's reach grows with the slice thickness (1.25 z/x voxels in plane,
// GradientKernel::gaussian), so the spacings alone could ask for any number of taps. Beyond
// 12 voxels either side an axis is sampled at a stride instead (every grid up to z/x 10 keeps
// every tap). At 0.5/0.5/12 (z/x 24, every third voxel in plane) the label-only phantom's
// normals are held to the figure measured with every tap.
TEST(Normals, SlicesThickerThanTheOperatorsReachTakeAStride) {
  const std::int64_t dims[3] = {192, 224, 9};
  const double e24 = label_only_normal_error(dims, glm::dvec3(0.5, 0.5, 12.0));
  std::printf("label-only normals at 0.5/0.5/12: mean error %.2f deg\n", e24);
  // Measured 2026-12-25: 4.86 degrees, and 4.86 with every tap (the test then took 1.15 s,
  // against 0.26).
  EXPECT_LT(e24, 5.0);
}

// An 8^3 volume at 1000/0.001/1 mm asked for 2.5 million taps a row of its operator and took
// minutes and gigabytes before its first normal (2026-12-25). An 8^3 ball at 1000/1000/0.001
// (a disc 8000 mm wide and 8 um thick, 22 million taps a voxel before) must take memory that
// grows with its 512 voxels, not with its spacings.
TEST(Normals, AMillionToOneSpacingTakesBoundedMemory) {
  auto v = std::make_shared<Volume>();
  v->dims[0] = v->dims[1] = v->dims[2] = 8;
  v->spacing = glm::dvec3(1000.0, 1000.0, 0.001);
  v->labels.assign(512, 0);
  for (int k = 0; k < 8; ++k) {
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 8; ++i) {
        const double r2 = (i - 3.5) * (i - 3.5) + (j - 3.5) * (j - 3.5) + (k - 3.5) * (k - 3.5);
        v->labels[static_cast<std::size_t>(i + 8 * (j + 8 * k))] = r2 < 9.0 ? 1 : 0;
      }
    }
  }
  Substance s;
  s.label = 1;
  const double before = peak_mib();
  Renderer r(v, {s});
  // Seen along the 0.001 mm axis, the disc is 200 pixels wide.
  r.set_view(View::anterior(256, 256, 8000.0 / 200.0).orbited(0, 90));
  const Frame& f = r.render();
  const double growth = peak_mib() - before;
  int covered = 0;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) covered += f.substance[p] >= 0 ? 1 : 0;
  std::printf("8^3 ball at 1000/1000/0.001 mm: %d px covered, peak memory +%.1f MiB\n", covered,
              growth);
  EXPECT_GT(covered, 100);
  EXPECT_LT(growth, 64.0);
}

}  // namespace
}  // namespace bsr::test
