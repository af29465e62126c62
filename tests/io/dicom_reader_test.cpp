// DICOM series (vtk_bridge/io/include/bsr_io/dicom_reader.hpp), on series this test writes
// with GDCM's own writer (tests/support/dicom_series_writer.hpp): an oblique grid comes back
// with its voxels, spacing, origin and orientation in LPS; a folder of two series lists both
// and reads the one named; files that are not DICOM, FIFOs and links out of the folder are
// skipped by name; a gap, a duplicate, a slice of another size, a cut file and a header that
// claims a huge image are refused with one line naming the file or folder, before memory of
// the claimed size is taken.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "bsr/error.hpp"
#include "bsr_io/dicom_reader.hpp"
#include "bsr_io/volume_loader.hpp"
#include "support/dicom_series_writer.hpp"
#include "support/temp_dir_test.hpp"

namespace bsr::io {
namespace {

namespace fs = std::filesystem;

// A 12 x 10 x 6 grid turned 20 degrees about (1, 2, 3), 0.8 / 0.9 / 2.5 mm, values that are
// stored * 2 - 1000 for int16 stored values, each voxel its own.
Volume oblique_grid() {
  Volume v;
  v.dims[0] = 12;
  v.dims[1] = 10;
  v.dims[2] = 6;
  v.spacing = {0.8, 0.9, 2.5};
  v.origin = {-40.0, 25.5, 110.25};
  v.direction = glm::dmat3(
      glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::normalize(glm::dvec3(1, 2, 3))));
  v.intensity.resize(static_cast<std::size_t>(v.voxel_count()));
  for (std::size_t i = 0; i < v.intensity.size(); ++i) {
    v.intensity[i] = static_cast<float>(2.0 * (static_cast<double>(i % 997) - 300.0) - 1000.0);
  }
  v.intensity_type = ScalarType::Float32;
  return v;
}

class Dicom : public test::TempDirTest {
 protected:
  test::DicomSeriesSpec spec(const std::string& uid) {
    test::DicomSeriesSpec s;
    s.series_uid = uid;
    s.slope = 2.0;
    s.intercept = -1000.0;
    return s;
  }
  void expect_refused(const std::string& folder, const std::string& uid,
                      const std::string& needle) {
    try {
      read_dicom_series(folder, uid);
      ADD_FAILURE() << "accepted " << folder;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
    }
  }
};

TEST_F(Dicom, AnObliqueSeriesComesBackInLps) {
  const Volume v = oblique_grid();
  test::DicomSeriesSpec s = spec("1.2.826.0.1.3680043.2.1125.1");
  // Names out of slice order: the slices are ordered by position, not by name.
  s.names = {"e.dcm", "b.dcm", "f.dcm", "a.dcm", "d.dcm", "c.dcm"};
  test::write_dicom_series(v, dir.string(), s);
  const LoadedVolume got = read_dicom_series(dir.string(), "");
  EXPECT_EQ(got.format, "dicom");
  EXPECT_FALSE(got.is_label_map);
  const Volume& g = got.volume;
  for (int a = 0; a < 3; ++a) EXPECT_EQ(g.dims[a], v.dims[a]);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(g.spacing[a], v.spacing[a], 1e-6);
    EXPECT_NEAR(g.origin[a], v.origin[a], 1e-4);
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(g.direction[a][b], v.direction[a][b], 1e-5);
  }
  ASSERT_EQ(g.intensity.size(), v.intensity.size());
  EXPECT_TRUE(std::equal(g.intensity.begin(), g.intensity.end(), v.intensity.begin()));
  EXPECT_EQ(got.scalar_type, ScalarType::Int16);  // integer values within int16
  // A voxel lands where the grid put it: the last voxel's world position.
  const glm::dvec3 ijk(11, 9, 5);
  const glm::dvec3 d = g.index_to_world(ijk) - v.index_to_world(ijk);
  EXPECT_LT(glm::length(d), 1e-3);
  // Through load_volume, as --intensity FOLDER reads it.
  EXPECT_EQ(load_volume(dir.string()).volume.intensity, g.intensity);
}

TEST_F(Dicom, AFolderOfTwoSeriesListsBothAndReadsTheOneNamed) {
  const Volume v = oblique_grid();
  test::DicomSeriesSpec a = spec("1.2.3.100");
  a.description = "axial CT";
  test::write_dicom_series(v, dir.string(), a);
  Volume small = v;
  small.dims[2] = 3;
  small.intensity.resize(static_cast<std::size_t>(small.voxel_count()));
  test::DicomSeriesSpec b = spec("1.2.3.200");
  b.description = "a scout";
  b.names = {"s0.dcm", "s1.dcm", "s2.dcm"};
  test::write_dicom_series(small, dir.string(), b);
  // Beside them: a text file, a FIFO, a link out of the folder and a subfolder.
  write("notes.txt", "not DICOM");
  ASSERT_EQ(::mkfifo((dir / "pipe.dcm").c_str(), 0600), 0);
  const fs::path outside = dir.parent_path() / ("bsr_outside_" + std::to_string(::getpid()));
  std::ofstream(outside) << "elsewhere";
  fs::create_symlink(outside, dir / "link.dcm");
  fs::create_directory(dir / "sub");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> warnings;
  const std::vector<DicomSeries> series = list_dicom_series(dir.string(), &warnings);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // the FIFO waits not
  fs::remove(outside);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].description, "a scout");  // by description
  EXPECT_EQ(series[0].files, 3u);
  EXPECT_EQ(series[1].uid, "1.2.3.100");
  EXPECT_EQ(series[1].files, 6u);
  EXPECT_EQ(series[1].modality, "CT");
  EXPECT_EQ(series[1].columns, 12);
  EXPECT_EQ(series[1].rows, 10);
  std::string all;
  for (const std::string& w : warnings) all += w + "\n";
  for (const char* skipped : {"notes.txt: not a DICOM file", "pipe.dcm", "link.dcm"}) {
    EXPECT_NE(all.find(skipped), std::string::npos) << all;
  }
  EXPECT_NE(all.find("outside its folder"), std::string::npos) << all;
  // Unnamed: refused, naming the choice; named: that one.
  expect_refused(dir.string(), "", "holds 2 series; choose one");
  expect_refused(dir.string(), "9.9.9", "holds no series '9.9.9'");
  EXPECT_EQ(read_dicom_series(dir.string(), "1.2.3.200").volume.dims[2], 3);
  ReadOptions o;
  o.dicom_series = "1.2.3.100";
  EXPECT_EQ(load_volume(dir.string(), o).volume.dims[2], 6);
}

TEST_F(Dicom, GapsDuplicatesAndMismatchedSlicesAreRefusedByName) {
  const Volume v = oblique_grid();
  // A gap: the third slice missing.
  test::write_dicom_series(v, dir.string(), spec("1.2.3.1"));
  fs::remove(dir / "slice_2.dcm");
  expect_refused(dir.string(), "", "not evenly spaced");
  // A duplicate: one slice twice under two names.
  fs::copy_file(dir / "slice_1.dcm", dir / "slice_2.dcm");
  expect_refused(dir.string(), "", "lie at the same position");
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A slice of another size in the series.
  test::write_dicom_series(v, dir.string(), spec("1.2.3.2"));
  Volume other = v;
  other.dims[0] = 8;
  other.dims[2] = 1;
  other.origin = v.index_to_world(glm::dvec3(0, 0, 6));
  other.intensity.assign(static_cast<std::size_t>(other.voxel_count()), 0.0f);
  test::DicomSeriesSpec s = spec("1.2.3.2");
  s.names = {"odd.dcm"};
  test::write_dicom_series(other, dir.string(), s);
  expect_refused(dir.string(), "", "odd.dcm: 8x10 pixels, the series' others 12x10");
}

TEST_F(Dicom, ACutFileAndAHugeClaimAreRefusedBeforeTheirMemory) {
  const Volume v = oblique_grid();
  test::write_dicom_series(v, dir.string(), spec("1.2.3.3"));
  // Cut: the last slice's pixel data ends early.
  const fs::path last = dir / "slice_5.dcm";
  fs::resize_file(last, fs::file_size(last) - 100);
  expect_refused(dir.string(), "",
                 "slice_5.dcm: element (7fe0,0010) claims 240 bytes, 140 are left");
  // Cut inside the pixel data element's own header (its tag and VR, no length).
  {
    std::ifstream in(last, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    in.close();
    const auto tag = bytes.rfind(std::string("\xe0\x7f\x10\x00", 4));
    ASSERT_NE(tag, std::string::npos);
    fs::resize_file(last, tag + 6);
  }
  // Refused, not skipped: a series without it would show as whole. (GDCM 3.0 asserts on it.)
  expect_refused(dir.string(), "", "slice_5.dcm: an element's header is cut");
  EXPECT_THROW(list_dicom_series(dir.string()), Error);
  fs::remove(last);
  // Rows and Columns claimed 65535 each (the bytes of their explicit-VR elements patched),
  // the files holding 240 bytes of pixels: refused from the header, fast.
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    in.close();
    for (const char element : {'\x10', '\x11'}) {  // (0028,0010) Rows, (0028,0011) Columns
      const std::string tag =
          std::string("\x28\x00", 2) + element + std::string("\x00US\x02\x00", 5);
      const auto at = bytes.find(tag);
      ASSERT_NE(at, std::string::npos);
      bytes[at + 8] = '\xff';
      bytes[at + 9] = '\xff';
    }
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << bytes;
  }
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused(dir.string(), "", "voxels, more than the");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  // One slice's worth under the voxel bound is still over the slice bound.
  ReadOptions roomy;
  roomy.max_voxels = std::uint64_t{1} << 40;
  try {
    read_dicom_series(dir.string(), "", roomy);
    ADD_FAILURE() << "accepted a 65535 x 65535 claim";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a slice of more than 256 MiB"), std::string::npos)
        << e.what();
  }
}

// A slice cut at every byte, and slices with bytes overwritten at random: each read ends in
// a bsr::Error or a volume, never in GDCM's asserts or a crash.
class DicomEncodings : public Dicom, public ::testing::WithParamInterface<bool> {};

TEST_P(DicomEncodings, CutOrCorruptedAtAnyByteIsAnErrorNotACrash) {
  Volume v = oblique_grid();
  v.dims[2] = 2;
  v.intensity.resize(static_cast<std::size_t>(v.voxel_count()));
  test::DicomSeriesSpec s = spec("1.2.3.9");
  s.implicit_vr = GetParam();
  test::write_dicom_series(v, dir.string(), s);
  const fs::path victim = dir / "slice_1.dcm";
  std::ifstream in(victim, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const auto attempt = [&](const std::string& bytes) {
    std::ofstream(victim, std::ios::binary | std::ios::trunc) << bytes;
    try {
      read_dicom_series(dir.string(), "");
      return true;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      return false;
    }
  };
  std::size_t refused = 0;
  for (std::size_t cut = 0; cut < good.size(); ++cut)
    refused += attempt(good.substr(0, cut)) ? 0 : 1;
  EXPECT_EQ(refused, good.size());  // every cut file is refused
  // 400 trials here; BSR_DICOM_TRIALS (and BSR_DICOM_SEED) run more, to look for another
  // assert in GDCM.
  const char* trials_env = std::getenv("BSR_DICOM_TRIALS");
  const char* seed_env = std::getenv("BSR_DICOM_SEED");
  const int trials = trials_env ? std::atoi(trials_env) : 400;
  std::mt19937 rng(seed_env ? static_cast<unsigned>(std::atoi(seed_env)) : 7u);
  for (int trial = 0; trial < trials; ++trial) {
    std::string bad = good;
    for (int k = 0; k < 4; ++k) {
      bad[std::uniform_int_distribution<std::size_t>(132, bad.size() - 1)(rng)] =
          static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
    }
    attempt(bad);
  }
  EXPECT_TRUE(attempt(good));
}

INSTANTIATE_TEST_SUITE_P(ExplicitAndImplicitVr, DicomEncodings, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? std::string("implicit") : std::string("explicit");
                         });

// Sequences nested 100,000 deep (undefined lengths, never closed) before the pixel data: the
// walk stops at its bound, no stack is exhausted.
TEST_F(Dicom, DeeplyNestedSequencesAreRefusedAtTheirBound) {
  Volume v = oblique_grid();
  test::write_dicom_series(v, dir.string(), spec("1.2.3.10"));
  const fs::path victim = dir / "slice_3.dcm";
  std::ifstream in(victim, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const auto pixels = bytes.rfind(std::string("\xe0\x7f\x10\x00", 4));
  ASSERT_NE(pixels, std::string::npos);
  // (0008,1140) SQ of undefined length, opening an item of undefined length, again and again.
  const std::string level = std::string("\x08\x00\x40\x11SQ\x00\x00\xff\xff\xff\xff", 12) +
                            std::string("\xfe\xff\x00\xe0\xff\xff\xff\xff", 8);
  std::string deep;
  for (int k = 0; k < 100000; ++k) deep += level;
  bytes.insert(pixels, deep);
  std::ofstream(victim, std::ios::binary | std::ios::trunc) << bytes;
  expect_refused(dir.string(), "", "slice_3.dcm: sequences nested deeper than 16");
}

TEST_F(Dicom, FoldersWithoutASeriesSayWhy) {
  expect_refused(dir.string(), "", "holds no DICOM image series");
  write("readme.txt", "hello");
  expect_refused(dir.string(), "", "not a DICOM file");
  expect_refused((dir / "readme.txt").string(), "", "is not a folder");
  EXPECT_THROW(list_dicom_series((dir / "missing").string()), Error);
}

}  // namespace
}  // namespace bsr::io
