// NIfTI through VTK's reader, geometry checked against the NIfTI-1 standard's own formulas.
// The files are written here byte by byte (an independent writer): every voxel holds its
// NIfTI index, so each voxel's world position after loading can be compared with where the
// standard puts that index.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/error.hpp"
#include "bsr_io/volume_loader.hpp"
#include "bsr_io/vtk_image_reader.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

struct NiftiSpec {
  int dims[3] = {4, 5, 6};
  int dim0 = 3, dim4 = 1;
  float pixdim[3] = {1.5f, 2.0f, 3.0f};
  float qfac = 1.0f;
  short qform_code = 1, sform_code = 0;
  float quat[3] = {0, 0, 0};  // b, c, d
  float qoffset[3] = {10, 20, 30};
  float srow[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  float slope = 0.0f, inter = 0.0f;
  std::size_t drop_bytes = 0;  // cut the file short
  bool header_only = false;    // no data (for sizes the data could not be written for)
};

// Voxel value of NIfTI index (i, j, k): the index itself, decodable.
std::int16_t code(int i, int j, int k) { return static_cast<std::int16_t>(i + 10 * j + 100 * k); }

std::string write_nifti(const fs::path& path, const NiftiSpec& s) {
  std::vector<char> h(352, 0);  // 348-byte header + 4-byte extension flag, vox_offset 352
  auto put = [&](std::size_t at, auto v) { std::memcpy(h.data() + at, &v, sizeof v); };
  put(0, std::int32_t{348});
  const std::int16_t dim[8] = {static_cast<std::int16_t>(s.dim0),
                               static_cast<std::int16_t>(s.dims[0]),
                               static_cast<std::int16_t>(s.dims[1]),
                               static_cast<std::int16_t>(s.dims[2]),
                               static_cast<std::int16_t>(s.dim4),
                               1,
                               1,
                               1};
  for (int i = 0; i < 8; ++i) put(40 + 2 * i, dim[i]);
  put(70, std::int16_t{4});   // DT_INT16
  put(72, std::int16_t{16});  // bitpix
  const float pix[8] = {s.qfac, s.pixdim[0], s.pixdim[1], s.pixdim[2], 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put(76 + 4 * i, pix[i]);
  put(108, 352.0f);
  put(112, s.slope);
  put(116, s.inter);
  put(252, s.qform_code);
  put(254, s.sform_code);
  for (int i = 0; i < 3; ++i) put(256 + 4 * i, s.quat[i]);
  for (int i = 0; i < 3; ++i) put(268 + 4 * i, s.qoffset[i]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) put(280 + 16 * r + 4 * c, s.srow[r][c]);
  }
  std::memcpy(h.data() + 344, "n+1", 4);
  std::string bytes(h.begin(), h.end());
  for (int k = 0; !s.header_only && k < s.dims[2] * s.dim4; ++k) {
    for (int j = 0; j < s.dims[1]; ++j) {
      for (int i = 0; i < s.dims[0]; ++i) {
        const std::int16_t v = code(i, j, k % s.dims[2]);
        bytes.append(reinterpret_cast<const char*>(&v), 2);
      }
    }
  }
  bytes.resize(bytes.size() - std::min(s.drop_bytes, bytes.size()));
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

// NIfTI-1 method 2: x = R [pixdim1 i, pixdim2 j, qfac pixdim3 k] + qoffset, R from the
// quaternion (b, c, d) with a = sqrt(1 - b^2 - c^2 - d^2). RAS.
glm::dvec3 qform_world(const NiftiSpec& s, int i, int j, int k) {
  const double b = s.quat[0], c = s.quat[1], d = s.quat[2];
  const double a = std::sqrt(std::max(0.0, 1.0 - b * b - c * c - d * d));
  const double r[3][3] = {
      {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
      {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
      {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
  const double q = s.qfac < 0 ? -1.0 : 1.0;
  const double p[3] = {double{s.pixdim[0]} * i, double{s.pixdim[1]} * j,
                       q * double{s.pixdim[2]} * k};
  glm::dvec3 x;
  for (int row = 0; row < 3; ++row) {
    x[row] = r[row][0] * p[0] + r[row][1] * p[1] + r[row][2] * p[2] + s.qoffset[row];
  }
  return x;
}

// NIfTI-1 method 3: x = srow [i j k 1]. RAS.
glm::dvec3 sform_world(const NiftiSpec& s, int i, int j, int k) {
  glm::dvec3 x;
  for (int row = 0; row < 3; ++row) {
    x[row] = double{s.srow[row][0]} * i + double{s.srow[row][1]} * j + double{s.srow[row][2]} * k +
             s.srow[row][3];
  }
  return x;
}

glm::dvec3 ras_to_lps(const glm::dvec3& x) { return {-x.x, -x.y, x.z}; }

// Every loaded voxel sits where the standard puts the NIfTI index its value encodes.
template <typename World>
void expect_geometry(const io::LoadedVolume& v, World&& world) {
  const Volume& vol = v.volume;
  double worst = 0.0;
  for (std::int64_t k = 0; k < vol.dims[2]; ++k) {
    for (std::int64_t j = 0; j < vol.dims[1]; ++j) {
      for (std::int64_t i = 0; i < vol.dims[0]; ++i) {
        const auto c = static_cast<int>(vol.intensity[i + vol.dims[0] * (j + vol.dims[1] * k)]);
        const glm::dvec3 expected = ras_to_lps(world(c % 10, (c / 10) % 10, c / 100));
        const glm::dvec3 got = vol.index_to_world(glm::dvec3(i, j, k));
        worst = std::max(worst, glm::length(got - expected));
      }
    }
  }
  EXPECT_LT(worst, 1e-4) << v.path;
}

class Nifti : public BadFiles {};

TEST_F(Nifti, QformRotationAndNegativeQfacPlaceEveryVoxel) {
  NiftiSpec s;
  s.qfac = -1.0f;
  // 45 degrees about z, then tilted: an oblique, left-handed index frame.
  s.quat[0] = 0.1f;
  s.quat[1] = -0.2f;
  s.quat[2] = 0.38268343f;
  const auto v = io::load_volume(write_nifti(dir / "q.nii", s));
  EXPECT_EQ(v.format, "nifti");
  EXPECT_EQ(v.space, "RAS (qform)");
  EXPECT_EQ(v.volume.dims[2], 6);
  EXPECT_GT(glm::determinant(v.volume.direction), 0.0);
  expect_geometry(v, [&](int i, int j, int k) { return qform_world(s, i, j, k); });
}

TEST_F(Nifti, SformWinsOverQformAndCarriesItsOwnScale) {
  NiftiSpec s;
  s.sform_code = 2;
  // Rotation of 30 degrees about x, spacings 0.8/0.9/2.2 in the sform (pixdim disagrees).
  const float c = std::cos(0.5235988f);
  const float sn = std::sin(0.5235988f);
  const float sp[3] = {0.8f, 0.9f, 2.2f};
  const float rot[3][3] = {{1, 0, 0}, {0, c, -sn}, {0, sn, c}};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) s.srow[r][col] = rot[r][col] * sp[col];
  }
  s.srow[0][3] = -40;
  s.srow[1][3] = 12;
  s.srow[2][3] = 7;
  for (const char* name : {"s.nii", "s_qfac.nii"}) {
    if (std::string(name) == "s_qfac.nii") s.qfac = -1.0f;  // the sform does not use qfac
    const auto v = io::load_volume(write_nifti(dir / name, s));
    EXPECT_EQ(v.space, "RAS (sform)");
    // A qfac the sform disagrees with is reported, and the sform is still used whole.
    EXPECT_EQ(v.warnings.size(), s.qfac < 0 ? 1u : 0u) << name;
    expect_geometry(v, [&](int i, int j, int k) { return sform_world(s, i, j, k); });
  }
}

TEST_F(Nifti, ShearedSformFallsBackToQformWithAWarning) {
  NiftiSpec s;
  s.sform_code = 1;
  s.srow[0][1] = 0.5f;  // shear: the i and j axes are not perpendicular
  const auto v = io::load_volume(write_nifti(dir / "shear.nii", s));
  EXPECT_EQ(v.space, "RAS (qform)");
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("sheared"), std::string::npos) << v.warnings[0];
  expect_geometry(v, [&](int i, int j, int k) { return qform_world(s, i, j, k); });
}

TEST_F(Nifti, GzipReadsTheSameVoxels) {
  NiftiSpec s;
  s.quat[2] = 0.5f;
  const std::string raw = write_nifti(dir / "z.nii", s);
  ASSERT_EQ(std::system(("gzip -k -f " + raw).c_str()), 0);
  const auto a = io::load_volume(raw);
  const auto b = io::load_volume(raw + ".gz");
  EXPECT_EQ(b.encoding, "gzip");
  EXPECT_TRUE(a.volume.intensity == b.volume.intensity);
  EXPECT_EQ(a.volume.direction, b.volume.direction);
}

TEST_F(Nifti, RescaleSlopeAppliedToIntensitiesRefusedForLabels) {
  NiftiSpec s;
  s.slope = 2.0f;
  s.inter = -5.0f;
  const std::string path = write_nifti(dir / "scaled.nii", s);
  const auto v = io::load_volume(path);
  EXPECT_EQ(v.volume.intensity_type, ScalarType::Float32);
  EXPECT_FLOAT_EQ(v.volume.intensity[1], 2.0f * code(1, 0, 0) - 5.0f);
  io::ReadOptions labels;
  labels.role = io::Role::Labels;
  expect_refused([&](const std::string& p) { io::load_volume(p, labels); }, path,
                 "must not be rescaled");
}

TEST_F(Nifti, BadFilesRefusedWithAClearMessage) {
  auto read = [](const std::string& p) { io::load_volume(p); };
  expect_refused(read, write("empty.nii", ""), "empty file");
  expect_refused(read, write("text.nii", std::string(400, 'x')), "sizeof_hdr");
  NiftiSpec s;
  s.drop_bytes = 100;
  expect_refused(read, write_nifti(dir / "short.nii", s), "truncated");
  NiftiSpec t;
  t.dim0 = 4;
  t.dim4 = 3;
  expect_refused(read, write_nifti(dir / "time.nii", t), "only single 3D volumes");
  NiftiSpec z;
  z.pixdim[1] = 0.0f;
  expect_refused(read, write_nifti(dir / "zero.nii", z), "pixdim[2]");
  NiftiSpec n;
  n.pixdim[0] = std::nanf("");
  expect_refused(read, write_nifti(dir / "nan.nii", n), "pixdim[1]");
  NiftiSpec big;
  big.dims[0] = big.dims[1] = big.dims[2] = 30000;
  big.header_only = true;
  expect_refused(read, write_nifti(dir / "big.nii", big), "over the limit");
  NiftiSpec neg;
  neg.dims[1] = -3;
  neg.header_only = true;
  expect_refused(read, write_nifti(dir / "neg.nii", neg), "must be positive");
  NiftiSpec sf;
  sf.sform_code = 1;
  sf.srow[1][1] = std::nanf("");
  expect_refused(read, write_nifti(dir / "nan_sform.nii", sf), "sform");
}

TEST_F(Nifti, TruncatedGzipRefused) {
  NiftiSpec s;
  s.dims[0] = s.dims[1] = s.dims[2] = 40;
  const std::string raw = write_nifti(dir / "t.nii", s);
  ASSERT_EQ(std::system(("gzip -f " + raw).c_str()), 0);
  const std::string gz = raw + ".gz";
  const auto size = fs::file_size(gz);
  fs::resize_file(gz, size / 2);
  expect_refused([](const std::string& p) { io::load_volume(p); }, gz, "end early");
}

}  // namespace
}  // namespace bsr::test
