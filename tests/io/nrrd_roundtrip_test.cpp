// Every NRRD variant the reader promises, written by an independent writer (Teem's unu,
// Debian teem-apps) from one known array, read back to the same voxels and geometry.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/nrrd_reader.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

constexpr int kX = 7, kY = 5, kZ = 3;

class NrrdRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::system("command -v teem-unu > /dev/null 2>&1") != 0) return;
    have_unu_ = true;
    dir_ = fs::temp_directory_path() / ("bsr_unu_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // Labels up to 1000: more than a byte holds, as in atlases with many structures.
    values_.resize(kX * kY * kZ);
    for (std::size_t i = 0; i < values_.size(); ++i) {
      values_[i] = static_cast<std::uint16_t>((i * 37) % 1000);
    }
    write_raw("v.raw", values_.data(), values_.size(), 0, "");
    // One slice per file, for LIST and numbered data files.
    for (int k = 0; k < kZ; ++k) {
      // (Built up with +=: GCC 12 warns falsely (-Wrestrict) on "s" + std::to_string(k).)
      std::string name = "s";
      name += std::to_string(k);
      name += ".raw";
      write_raw(name, values_.data() + k * kX * kY, kX * kY, 0, "");
    }
    write_raw("skip.raw", values_.data(), values_.size(), 17, "");
    write_raw("lines.raw", values_.data(), values_.size(), 0, "first text line\nsecond one\n");
  }
  static void TearDownTestSuite() {
    if (have_unu_) fs::remove_all(dir_);
  }
  void SetUp() override {
    if (!have_unu_) GTEST_SKIP() << "teem-unu (Debian teem-apps) is not installed";
  }

  static void write_raw(const std::string& name, const std::uint16_t* v, std::size_t n, int skip,
                        const std::string& lines) {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << lines << std::string(static_cast<std::size_t>(skip), '\x55');
    for (std::size_t i = 0; i < n; ++i) {  // little endian
      out.put(static_cast<char>(v[i] & 0xFF));
      out.put(static_cast<char>(v[i] >> 8));
    }
  }
  // Runs teem-unu in the test folder.
  static void unu(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && teem-unu " + args + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static io::LoadedVolume read(const std::string& name) {
    io::ReadOptions o;
    o.role = io::Role::Labels;
    return io::read_nrrd((dir_ / name).string(), o);
  }
  void expect_known(const io::LoadedVolume& v, const std::string& what) {
    ASSERT_EQ(v.volume.dims[0], kX) << what;
    ASSERT_EQ(v.volume.dims[1], kY) << what;
    ASSERT_EQ(v.volume.dims[2], kZ) << what;
    EXPECT_TRUE(v.volume.labels == values_) << what;
  }

  static inline bool have_unu_ = false;
  static inline fs::path dir_;
  static inline std::vector<std::uint16_t> values_;
};

const std::string kGeometry =
    "-spc LPS -orig \"(10,-20,30)\" -dirs \"(0.8,0.6,0) (-0.6,0.8,0) (0,0,2.5)\"";
const std::string kMake = "make -t ushort -s 7 5 3 -e raw -en little ";

TEST_F(NrrdRoundTrip, EveryEncodingAndEndianness) {
  unu(kMake + "-i v.raw " + kGeometry + " -o base.nrrd");
  for (const std::string enc : {"raw", "gzip", "bzip2", "ascii", "hex"}) {
    unu("save -i base.nrrd -f nrrd -e " + enc + " -o " + enc + ".nrrd");
    const auto v = read(enc + ".nrrd");
    EXPECT_EQ(v.encoding, enc);
    expect_known(v, enc);
  }
  unu("save -i base.nrrd -f nrrd -e raw -en big -o big.nrrd");
  expect_known(read("big.nrrd"), "big endian");
}

TEST_F(NrrdRoundTrip, ObliqueDirectionsAndOriginAreKept) {
  unu(kMake + "-i v.raw " + kGeometry + " -o base.nrrd");
  const auto v = read("base.nrrd");
  expect_known(v, "oblique");
  EXPECT_NEAR(v.volume.spacing.x, 1.0, 1e-12);
  EXPECT_NEAR(v.volume.spacing.z, 2.5, 1e-12);
  EXPECT_NEAR(v.volume.direction[0].x, 0.8, 1e-12);
  EXPECT_NEAR(v.volume.direction[0].y, 0.6, 1e-12);
  EXPECT_NEAR(v.volume.direction[1].x, -0.6, 1e-12);
  EXPECT_EQ(v.volume.origin, glm::dvec3(10, -20, 30));
  // Voxel (1, 0, 0) is one step along the first direction from the origin.
  const glm::dvec3 p = v.volume.index_to_world({1, 0, 0});
  EXPECT_NEAR(p.x, 10.8, 1e-12);
  EXPECT_NEAR(p.y, -19.4, 1e-12);
}

TEST_F(NrrdRoundTrip, RasSpaceBecomesLps) {
  unu(kMake +
      "-i v.raw -spc RAS -orig \"(10,-20,30)\" -dirs \"(1,0,0) (0,1,0) (0,0,2)\" -o ras.nrrd");
  const auto v = read("ras.nrrd");
  expect_known(v, "RAS");
  EXPECT_EQ(v.volume.origin, glm::dvec3(-10, 20, 30));
  EXPECT_EQ(v.volume.direction[0], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(v.volume.direction[1], glm::dvec3(0, -1, 0));
  EXPECT_EQ(v.volume.direction[2], glm::dvec3(0, 0, 1));
}

TEST_F(NrrdRoundTrip, DetachedHeadersSkipsListsAndPatterns) {
  unu(kMake + "-h -i v.raw " + kGeometry + " -o detached.nhdr");
  expect_known(read("detached.nhdr"), "detached");
  unu(kMake + "-h -i skip.raw -bs 17 -o byteskip.nhdr");
  expect_known(read("byteskip.nhdr"), "byte skip");
  unu(kMake + "-h -i lines.raw -ls 2 -o lineskip.nhdr");
  expect_known(read("lineskip.nhdr"), "line skip");
  unu(kMake + "-h -i s0.raw s1.raw s2.raw -o list.nhdr");
  expect_known(read("list.nhdr"), "LIST");
  unu(kMake + "-h -i s%d.raw 0 2 1 -o pattern.nhdr");
  expect_known(read("pattern.nhdr"), "numbered");
}

// Compressed data cut short: refused, not shown as a partial volume.
TEST_F(NrrdRoundTrip, TruncatedCompressedDataIsRefused) {
  unu(kMake + "-i v.raw " + kGeometry + " -o base.nrrd");
  for (const std::string enc : {"gzip", "bzip2"}) {
    unu("save -i base.nrrd -f nrrd -e " + enc + " -o whole_" + enc + ".nrrd");
    const fs::path whole = dir_ / ("whole_" + enc + ".nrrd");
    const fs::path cut = dir_ / ("cut_" + enc + ".nrrd");
    fs::copy_file(whole, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, fs::file_size(whole) - 40);
    EXPECT_THROW(read("cut_" + enc + ".nrrd"), Error) << enc;
  }
}

// A 3D Slicer segmentation whose two segments overlap: two layers, both with label value 1.
TEST_F(NrrdRoundTrip, LayeredSegNrrdKeepsOverlappingSegmentsApart) {
  // Layer 0: x < 3 and y < 3; layer 1: x >= 1 and y >= 1, on a 4x4x4 grid.
  std::vector<std::uint8_t> data(2 * 4 * 4 * 4, 0);
  for (int z = 0; z < 4; ++z) {
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) {
        const int i = x + 4 * (y + 4 * z);
        data[static_cast<std::size_t>(2 * i)] = x < 3 && y < 3 ? 1 : 0;
        data[static_cast<std::size_t>(2 * i + 1)] = x >= 1 && y >= 1 ? 1 : 0;
      }
    }
  }
  std::ofstream(dir_ / "layers.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  unu("make -i layers.raw -t uchar -s 2 4 4 4 -e raw -k list domain domain domain -spc LPS "
      "-orig \"(0,0,0)\" -dirs \"none (1,0,0) (0,1,0) (0,0,1)\" "
      "-kv Segment0_LabelValue:=1 Segment0_Layer:=0 Segment0_Name:=first "
      "Segment1_LabelValue:=1 Segment1_Layer:=1 Segment1_Name:=second -o layers.seg.nrrd");
  const auto v = io::read_nrrd((dir_ / "layers.seg.nrrd").string());
  ASSERT_EQ(v.segments.size(), 2u);
  EXPECT_EQ(v.segments[0].name, "first");
  EXPECT_EQ(v.segments[1].name, "second");
  EXPECT_NE(v.segments[0].label, v.segments[1].label);  // two substances, not one
  EXPECT_EQ(v.volume.dims[0], 4);
  // Layer 1 wins the overlap: "second" owns its 3x3 square, "first" the rest of its own.
  EXPECT_EQ(v.segments[1].voxels, 3u * 3u * 4u);
  EXPECT_EQ(v.segments[0].voxels, (9u - 4u) * 4u);
}

}  // namespace
}  // namespace bsr::test
