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
#include "bsr_io/file_gate.hpp"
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

// A segment's layer and value must be ones the file holds, and tell it apart from the others:
// a 3-D label map has one layer, 0, and two segments with one value on one layer would share
// its voxels. Each was read before 2026-12-25 (the 3-D file's layer 7 shown as layer 0's; the
// shared value refused later by the renderer, in a line that did not name the file).
TEST_F(BadNrrd, SegmentLayersAndValuesMustBeTheFilesOwn) {
  const std::string seg = "encoding: raw\nSegment0_Name:=A\nSegment0_LabelValue:=1\n";
  const std::string data = "\n" + std::string(1000, '\1');
  for (const char* layer : {"7", "-1", "1x", "99999999999999999999"}) {
    expect_refused(write("layer.seg.nrrd", kHead + seg + "Segment0_Layer:=" + layer + "\n" + data),
                   std::string("is on layer '") + layer + "', but the file holds one layer");
  }
  expect_refused(
      write("shared.seg.nrrd", kHead + seg + "Segment1_Name:=B\nSegment1_LabelValue:=1\n" + data),
      "segments 'A' and 'B' both take value 1 on layer 0");
  const std::string layered =
      "NRRD0004\ntype: unsigned char\ndimension: 4\nsizes: 2 10 10 10\nkinds: list domain "
      "domain domain\n";
  expect_refused(
      write("layered.seg.nrrd", layered + seg + "Segment0_Layer:=2\n\n" + std::string(2000, '\1')),
      "is on layer '2', but the file holds layers 0..1");
  // The same value on two layers is two segments (3D Slicer's overlapping segments).
  const std::string two =
      write("two.seg.nrrd", layered + seg +
                                "Segment0_Layer:=0\nSegment1_Name:=B\n"
                                "Segment1_LabelValue:=1\nSegment1_Layer:=1\n\n" +
                                std::string(2000, '\1'));
  const io::LoadedVolume v = io::read_nrrd(two);
  ASSERT_EQ(v.segments.size(), 2u);
  EXPECT_NE(v.segments[0].label, v.segments[1].label);
}

// A space must place the three axes: one of 2 dimensions cannot, and one of 4 (a "-time"
// space) only where no axis moves along the fourth. Before 2026-12-25 both were read with
// their directions dropped, as unit spacing on the identity.
TEST_F(BadNrrd, SpacesThatCannotPlaceThreeAxesAreRefused) {
  const std::string data = "encoding: raw\n\n" + std::string(1000, '\1');
  expect_refused(write("2d.nrrd", kHead +
                                      "space dimension: 2\n"
                                      "space directions: (1,0) (0,1) (1,1)\n" +
                                      data),
                 "places its axes in a 2-dimensional space");
  expect_refused(write("4d.nrrd", kHead +
                                      "space: left-posterior-superior-time\n"
                                      "space directions: (1,0,0,0) (0,1,0,0) (0,0,1,2)\n" +
                                      data),
                 "moves its axes along the fourth dimension");
  const io::LoadedVolume v =
      io::read_nrrd(write("time.nrrd", kHead +
                                           "space: right-anterior-superior-time\n"
                                           "space directions: (2,0,0,0) (0,3,0,0) (0,0,4,0)\n"
                                           "space origin: (10,20,30,0)\n" +
                                           data));
  EXPECT_DOUBLE_EQ(v.volume.spacing.x, 2.0);
  EXPECT_DOUBLE_EQ(v.volume.spacing.y, 3.0);
  EXPECT_DOUBLE_EQ(v.volume.spacing.z, 4.0);
  // RAS to LPS, as for a 3-D right-anterior-superior space.
  EXPECT_DOUBLE_EQ(v.volume.direction[0].x, -1.0);
  EXPECT_DOUBLE_EQ(v.volume.origin.x, -10.0);
  EXPECT_DOUBLE_EQ(v.volume.origin.z, 30.0);
}

// Names are shown in a terminal and a Qt table, and saved in JSON sessions: a name's control
// characters (an escape sequence) and its bytes that are not UTF-8 (Latin-1) become U+FFFD,
// and valid UTF-8 is kept. The raw name had recoloured `bsr-viewer info`'s terminal.
TEST_F(BadNrrd, SegmentNamesAreShownAsUtf8WithoutControlCharacters) {
  const std::string name = "\x1b[31mA\x07 \xe9t\xc3\xa9 \xf0\x9f\xa7\xa0 \xc2\x9b";
  const std::string path =
      write("names.seg.nrrd", kHead + "encoding: raw\nSegment0_Name:=" + name +
                                  "\nSegment0_LabelValue:=1\n\n" + std::string(1000, '\1'));
  const io::LoadedVolume v = io::read_nrrd(path);
  ASSERT_EQ(v.segments.size(), 1u);
  const std::string r = "\xEF\xBF\xBD";
  EXPECT_EQ(v.segments[0].name, r + "[31mA" + r + " " + r + "t\xc3\xa9 \xf0\x9f\xa7\xa0 " + r);
  EXPECT_NO_THROW(static_cast<void>(nlohmann::json(v.segments[0].name).dump()));
}

TEST(DisplayText, KeepsUtf8AndReplacesWhatIsNot) {
  const std::string r = "\xEF\xBF\xBD";
  EXPECT_EQ(io::display_text("plain text"), "plain text");
  EXPECT_EQ(io::display_text("\xc3\xa9\xe2\x82\xac\xf0\x9f\xa7\xa0"),
            "\xc3\xa9\xe2\x82\xac\xf0\x9f\xa7\xa0");               // e acute, euro, brain
  EXPECT_EQ(io::display_text("\xc0\xaf"), r + r);                  // overlong '/'
  EXPECT_EQ(io::display_text("\xed\xa0\x80"), r + r + r);          // a surrogate
  EXPECT_EQ(io::display_text("\xf4\x90\x80\x80"), r + r + r + r);  // past U+10FFFF
  EXPECT_EQ(io::display_text("a\xe2\x82"), "a" + r + r);           // cut at the end
  EXPECT_EQ(io::display_text(std::string("a\0b\tc\x7f", 6)), "a" + r + "b" + r + "c" + r);
  EXPECT_EQ(io::display_text("\xc2\x85"), r);  // C1 NEL, one character
}

}  // namespace
}  // namespace bsr::test
