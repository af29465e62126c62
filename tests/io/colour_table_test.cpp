// Colour tables beside a label map, and the default palette.
#include <gtest/gtest.h>

#include <string>

#include "bsr_io/colour_table.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

class ColourTables : public BadFiles {
 protected:
  io::LoadedVolume labels(std::vector<std::uint16_t> values) {
    io::LoadedVolume v;
    v.is_label_map = true;
    v.volume.dims[0] = static_cast<std::int64_t>(values.size());
    v.volume.dims[1] = v.volume.dims[2] = 1;
    v.volume.labels = std::move(values);
    return v;
  }
};

TEST_F(ColourTables, ItkSnapAndSlicerFilesNameTheLabels) {
  const std::string snap = write("labels.txt",
                                 "################################################\n"
                                 "# ITK-SnAP Label Description File\n"
                                 "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                                 "    1   255    0    0        1  1  1    \"tumour core\"\n"
                                 "  300     0  128  255     0.5  1  1    \"oedema, left\"\n");
  const auto t = io::read_colour_table(snap);
  ASSERT_EQ(t.size(), 2u);  // the clear label is the background
  EXPECT_EQ(t[0].name, "tumour core");
  EXPECT_EQ(t[1].label, 300);
  EXPECT_EQ(t[1].name, "oedema, left");
  EXPECT_NEAR(t[1].colour.g, 128.0f / 255.0f, 1e-6f);

  const std::string slicer = write("table.ctbl",
                                   "# Color table file\n# 3 values\n0 Background 0 0 0 0\n"
                                   "4 white_matter 250 250 225 255\n7 ventricles 88 106 215 255\n");
  auto volume = labels({0, 4, 4, 7, 9});
  io::apply_colour_table(volume, io::read_colour_table(slicer));
  ASSERT_EQ(volume.segments.size(), 3u);
  EXPECT_EQ(volume.segments[0].name, "white_matter");
  EXPECT_EQ(volume.segments[0].voxels, 2u);
  EXPECT_EQ(volume.segments[1].name, "ventricles");
  EXPECT_EQ(volume.segments[2].name, "label 9");  // in the data, not in the table
}

// A table's names reach the terminal, the substance table and saved sessions as
// io::display_text makes them: control characters and bytes that are not UTF-8 as U+FFFD.
TEST_F(ColourTables, NamesAreShownAsUtf8WithoutControlCharacters) {
  const std::string r = "\xEF\xBF\xBD";
  const auto snap = io::read_colour_table(
      write("snap.txt", "    1   255    0    0        1  1  1    \"\x1b]0;x\x07gr\xe9y\"\n"));
  ASSERT_EQ(snap.size(), 1u);
  EXPECT_EQ(snap[0].name, r + "]0;x" + r + "gr" + r + "y");
  const auto slicer =
      io::read_colour_table(write("table.ctbl", "4 wh\xc3\xadte\x1b[2J 250 250 225 255\n"));
  ASSERT_EQ(slicer.size(), 1u);
  EXPECT_EQ(slicer[0].name, "wh\xc3\xadte" + r + "[2J");
}

TEST_F(ColourTables, DefaultPaletteIsDeterministicAndDistinct) {
  auto a = labels({1, 2, 3, 1000});
  auto b = labels({1000, 3, 2, 1});
  io::add_default_segments(a);
  io::add_default_segments(b);
  ASSERT_EQ(a.segments.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(a.segments[i].label, b.segments[i].label);
    EXPECT_EQ(a.segments[i].colour, b.segments[i].colour);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(a.segments[i].colour[c], 0.0f);
      EXPECT_LE(a.segments[i].colour[c], 1.0f);
    }
  }
  EXPECT_NE(a.segments[0].colour, a.segments[1].colour);
}

TEST_F(ColourTables, MalformedTablesAreRefused) {
  const auto read = [](const std::string& p) { io::read_colour_table(p); };
  expect_refused(read, write("bright.txt", "1 300 0 0 1 1 1 \"x\"\n"), "line 1: colour component");
  expect_refused(read, write("short.ctbl", "# t\n2 name 10 20\n"),
                 "line 2: expected IDX NAME R G B A");
  expect_refused(read, write("quote.txt", "1 1 2 3 1 1 1 \"open\n"), "no closing quote");
  expect_refused(read, write("empty.ctbl", "# nothing\n"), "names no label");
  expect_refused(read, write("huge.ctbl", "70000 big 1 2 3 4\n"), "outside 0..65535");
}

}  // namespace
}  // namespace bsr::test
