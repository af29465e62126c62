// NRRD through Teem: the real data in BSR_SHARED_DATA_DIR, and bad files refused with one line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include "bsr/error.hpp"
#include "bsr_io/nrrd_reader.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

#define SKIP_WITHOUT(file) \
  if (!fs::exists(file)) GTEST_SKIP() << "no " << (file) << " (../shared/data absent)"

TEST(NrrdReader, FrogSegNrrdKeepsNamesColoursAndGeometry) {
  const fs::path seg = kData / "frog" / "frog.seg.nrrd";
  SKIP_WITHOUT(seg);
  const io::LoadedVolume v = io::read_nrrd(seg.string());
  EXPECT_EQ(v.format, "seg.nrrd");
  EXPECT_EQ(v.encoding, "gzip");
  EXPECT_TRUE(v.is_label_map);
  EXPECT_EQ(v.volume.dims[0], 500);
  EXPECT_EQ(v.volume.dims[1], 470);
  EXPECT_EQ(v.volume.dims[2], 136);
  EXPECT_DOUBLE_EQ(v.volume.spacing.z, 1.5);
  // The manifest, written independently of the file, names every tissue and its colour.
  std::ifstream in(kData / "MANIFEST.json");
  const auto manifest = nlohmann::json::parse(in);
  const auto& expected = manifest["frog"]["segments"];
  ASSERT_EQ(v.segments.size(), expected.size());
  std::uint64_t labelled = 0;
  for (std::size_t i = 0; i < v.segments.size(); ++i) {
    const auto& s = v.segments[i];
    EXPECT_EQ(s.label, expected[i][0].get<int>());
    EXPECT_EQ(s.name, expected[i][1].get<std::string>());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.colour[c], expected[i][2][c].get<double>(), 1e-6);
    EXPECT_GT(s.voxels, 0u) << s.name;
    labelled += s.voxels;
  }
  std::uint64_t nonzero_named = 0;
  for (std::uint16_t l : v.volume.labels) nonzero_named += l >= 1 && l <= 15 ? 1 : 0;
  EXPECT_EQ(labelled, nonzero_named);
}

TEST(NrrdReader, PlainLabelNrrdMatchesTheSegNrrdVoxelForVoxel) {
  const fs::path seg = kData / "frog" / "frog.seg.nrrd";
  const fs::path plain = kData / "frog" / "frog_labels.nrrd";
  SKIP_WITHOUT(seg);
  SKIP_WITHOUT(plain);
  io::ReadOptions labels;
  labels.role = io::Role::Labels;
  const auto a = io::read_nrrd(plain.string(), labels);
  const auto b = io::read_nrrd(seg.string());
  EXPECT_TRUE(a.segments.empty());
  EXPECT_TRUE(a.volume.labels == b.volume.labels);
  EXPECT_EQ(a.volume.spacing, b.volume.spacing);
}

TEST(NrrdReader, EncodingsEndiannessAndDetachedHeadersGiveOneVolume) {
  const fs::path dir = kData / "nrrd";
  SKIP_WITHOUT(dir / "head_mr_u8_raw.nrrd");
  const auto raw = io::read_nrrd((dir / "head_mr_u8_raw.nrrd").string());
  const auto detached = io::read_nrrd((dir / "head_mr_detached.nhdr").string());
  const auto be16 = io::read_nrrd((dir / "head_mr_s16_bigendian.nrrd").string());
  const auto gz32 = io::read_nrrd((dir / "head_mr_f32_gzip.nrrd").string());
  EXPECT_TRUE(raw.volume.intensity == detached.volume.intensity);
  EXPECT_EQ(be16.scalar_type, ScalarType::Int16);
  EXPECT_EQ(gz32.scalar_type, ScalarType::Float32);
  for (const auto* v : {&detached, &be16, &gz32}) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(v->volume.dims[a], raw.volume.dims[a]);
    EXPECT_EQ(v->volume.spacing, raw.volume.spacing);
  }
  // VTK's own NRRD reader (which keeps no orientation, but decodes the voxels) agrees on every
  // voxel of the big-endian int16 and the gzip float32 files.
  for (const auto* v : {&be16, &gz32}) {
    auto reader = vtkSmartPointer<vtkNrrdReader>::New();
    reader->SetFileName(v->path.c_str());
    reader->Update();
    vtkDataArray* scalars = reader->GetOutput()->GetPointData()->GetScalars();
    ASSERT_NE(scalars, nullptr);
    ASSERT_EQ(static_cast<std::size_t>(scalars->GetNumberOfTuples()), v->volume.intensity.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < v->volume.intensity.size(); ++i) {
      differ += scalars->GetTuple1(static_cast<vtkIdType>(i)) != v->volume.intensity[i] ? 1 : 0;
    }
    EXPECT_EQ(differ, 0u) << v->path;
  }
}

class BadNrrd : public BadFiles {
 protected:
  void expect_refused(const std::string& path, const std::string& needle) {
    BadFiles::expect_refused([](const std::string& p) { io::read_nrrd(p); }, path, needle);
  }
};

const std::string kHead = "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 10 10 10\n";

TEST_F(BadNrrd, RefusedWithAClearMessage) {
  expect_refused(write("empty.nrrd", ""), "empty file");
  expect_refused(write("text.nrrd", "hello, world\n"), "not a NRRD file");
  expect_refused(write("long.nrrd", kHead + "# " + std::string(1100, 'x') + "\n"),
                 "longer than 1000 characters");
  expect_refused(write("abs.nhdr", kHead + "encoding: raw\ndata file: /etc/passwd\n"),
                 "absolute path");
  expect_refused(write("up.nhdr", kHead + "encoding: raw\ndata file: ../secret.raw\n"),
                 "leaves the header's folder");
  expect_refused(write("fmt.nhdr", kHead + "encoding: raw\ndata file: slice%s.raw 1 10 1 2\n"),
                 "integer conversion");
  expect_refused(write("step.nhdr", kHead + "encoding: raw\ndata file: slice%03d.raw 1 10 -1 2\n"),
                 "never reaches");
  expect_refused(write("missing.nhdr", kHead + "encoding: raw\ndata file: nowhere.raw\n"),
                 "nowhere.raw");
  expect_refused(write("short.nrrd", kHead + "encoding: raw\n\n" + std::string(500, '\1')),
                 "needs 1000 bytes");
  expect_refused(write("overflow.nrrd",
                       "NRRD0004\ntype: unsigned char\ndimension: 3\n"
                       "sizes: 4294967296 4294967296 4294967296\nencoding: raw\n\n"),
                 "overflow");
  expect_refused(write("huge.nrrd",
                       "NRRD0004\ntype: unsigned char\ndimension: 3\n"
                       "sizes: 2000 2000 2000\nencoding: raw\n\n"),
                 "over the limit");
  expect_refused(write("flat.nrrd",
                       "NRRD0004\ntype: unsigned char\ndimension: 2\nsizes: 10 10\n"
                       "encoding: raw\n\n" +
                           std::string(100, '\1')),
                 "2 dimensions");
  expect_refused(write("label.seg.nrrd", kHead + "encoding: raw\nSegment0_LabelValue:=abc\n\n" +
                                             std::string(1000, '\1')),
                 "is not a label value");
  expect_refused(write("colour.seg.nrrd", kHead +
                                              "encoding: raw\nSegment0_LabelValue:=1\n"
                                              "Segment0_Color:=1.5 0 nan\n\n" +
                                              std::string(1000, '\1')),
                 "must be three numbers in [0, 1]");
  expect_refused(write("float.seg.nrrd",
                       "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\n"
                       "encoding: ascii\n\n1 2 3 4 5 6 7 8\n"),
                 "integer data");
}

}  // namespace
}  // namespace bsr::test
