// Every file is hostile: one test per class of attack on the readers, each building its own
// input. A refusal must be one line that names the file and the fault, print nothing raw,
// come at once (no FIFO wait, no runaway read) and allocate nothing a header merely claims.
#include <bzlib.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedShortArray.h>
#include <vtkXMLImageDataWriter.h>

#include "bsr/error.hpp"
#include "bsr_io/colour_table.hpp"
#include "bsr_io/nrrd_reader.hpp"
#include "bsr_io/volume_loader.hpp"
#include "bsr_io/vtk_messages.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

// The process's peak resident memory in MiB. CTest runs each test in a process of its own
// (gtest_discover_tests), so the growth over a test is the test's own.
double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

std::string gzip(const std::string& data, bool zlib_header = false) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, zlib_header ? 15 : 15 + 16, 9, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, data.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// `prefix` then `zeros` zero bytes, gzip-compressed a chunk at a time: a bomb made without
// holding what it inflates to.
std::string gzip_zeros(const std::string& prefix, std::size_t zeros, bool zlib_header = false) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, zlib_header ? 15 : 15 + 16, 9, Z_DEFAULT_STRATEGY);
  std::string out;
  const std::string chunk(1 << 20, '\0');
  std::vector<char> buf(1 << 16);
  auto feed = [&](const char* p, std::size_t n, int flush) {
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(p));
    z.avail_in = static_cast<uInt>(n);
    do {
      z.next_out = reinterpret_cast<Bytef*>(buf.data());
      z.avail_out = static_cast<uInt>(buf.size());
      deflate(&z, flush);
      out.append(buf.data(), buf.size() - z.avail_out);
    } while (z.avail_out == 0);
  };
  feed(prefix.data(), prefix.size(), Z_NO_FLUSH);
  for (std::size_t left = zeros; left > 0;) {
    const std::size_t n = std::min(left, chunk.size());
    left -= n;
    feed(chunk.data(), n, left == 0 ? Z_FINISH : Z_NO_FLUSH);
  }
  deflateEnd(&z);
  return out;
}

std::string bzip2(const std::string& data) {
  std::vector<char> out(data.size() / 50 + 4096);
  auto n = static_cast<unsigned>(out.size());
  BZ2_bzBuffToBuffCompress(out.data(), &n, const_cast<char*>(data.data()),
                           static_cast<unsigned>(data.size()), 9, 0, 0);
  return {out.data(), n};
}

// A NIfTI-1 single file: int16 voxels (datatype 4) unless told otherwise.
struct Nii {
  int dims[3] = {4, 3, 2};
  std::int16_t datatype = 4, bitpix = 16;
  std::int32_t sizeof_hdr = 348;
  float vox_offset = 352.0f;
  std::size_t data_bytes = 4 * 3 * 2 * 2;
  std::string bytes() const {
    std::string h(352, '\0');
    auto put = [&](std::size_t at, auto v) { std::memcpy(h.data() + at, &v, sizeof v); };
    put(0, sizeof_hdr);
    const std::int16_t dim[8] = {3,
                                 static_cast<std::int16_t>(dims[0]),
                                 static_cast<std::int16_t>(dims[1]),
                                 static_cast<std::int16_t>(dims[2]),
                                 1,
                                 1,
                                 1,
                                 1};
    for (int i = 0; i < 8; ++i) put(40 + 2 * i, dim[i]);
    put(70, datatype);
    put(72, bitpix);
    for (int i = 0; i < 8; ++i) put(76 + 4 * i, 1.0f);
    put(108, vox_offset);
    std::memcpy(h.data() + 344, "n+1", 4);
    return h + std::string(data_bytes, '\1');
  }
};

class Hostile : public BadFiles {
 protected:
  // The load is refused with one short line naming the file and holding `needle`, and
  // nothing is printed on stderr by any library.
  void refused(const std::string& path, const std::string& needle,
               const io::ReadOptions& options = {}) {
    ::testing::internal::CaptureStderr();
    std::string msg;
    try {
      io::load_volume(path, options);
    } catch (const Error& e) {
      msg = e.what();
    } catch (const std::exception& e) {
      msg = std::string("not a bsr::Error: ") + e.what();
    }
    const std::string printed = ::testing::internal::GetCapturedStderr();
    ASSERT_FALSE(msg.empty()) << path << " was read; expected a refusal mentioning " << needle;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_LT(msg.size(), path.size() + 300) << msg;
    EXPECT_TRUE(printed.empty()) << "printed raw: " << printed;
  }
  std::string nrrd(const std::string& name, const std::string& fields,
                   const std::string& data = "") {
    return write(name, "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 4 3 2\n" + fields +
                           (data.empty() ? "" : "\n" + data));
  }
  std::string fifo(const std::string& name) {
    const auto p = (dir / name).string();
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
};

// --- Crashes -------------------------------------------------------------------------------

TEST_F(Hostile, NrrdPatternWiderThanTenDigitsIsRefusedBeforeTeem) {
  refused(nrrd("wide.nhdr", "encoding: raw\ndata file: %0200d 1 1 1 3\n"), "wider than 10");
  refused(nrrd("two.nhdr", "encoding: raw\ndata file: %d%d 1 2 1 2\n"), "more than one %");
  refused(nrrd("str.nhdr", "encoding: raw\ndata file: %s 1 2 1 2\n"), "one integer conversion");
}

TEST_F(Hostile, NiftiDatatypesNoVolumeHasAreRefusedBeforeVtk) {
  Nii n;
  n.datatype = 999;
  refused(write("dt999.nii", n.bytes()), "datatype 999");
  n.datatype = 32;  // complex64
  n.bitpix = 64;
  refused(write("complex.nii", n.bytes()), "datatype 32");
  n = Nii{};
  n.bitpix = 8;  // int16 data, bitpix 8
  refused(write("bitpix.nii", n.bytes()), "bitpix 8");
}

// --- Files outside the header's folder -----------------------------------------------------

TEST_F(Hostile, NrrdDataFilesOutsideTheFolderAreRefusedHoweverSpelled) {
  refused(nrrd("abs.nhdr", "encoding: raw\nDATA FILE: /etc/passwd\n"), "absolute path");
  refused(nrrd("mixed.nhdr", "encoding: raw\nData File: /etc/passwd\n"), "absolute path");
  refused(nrrd("cr.nhdr", "encoding: raw\n# note\rdata file: /etc/passwd\n"), "absolute path");
  refused(nrrd("crlf.nhdr", "encoding: raw\r\ndatafile: ../x.raw\r\n"), "'..'");
  refused(nrrd("list.nhdr", "encoding: raw\ndata file: LIST 2\rok.raw\r/etc/passwd\n"),
          "absolute path");
  // A link beside the header that points elsewhere.
  const fs::path outside = dir.parent_path() / ("bsr_outside_" + std::to_string(::getpid()));
  std::ofstream(outside, std::ios::binary) << std::string(24, '\1');
  fs::create_symlink(outside, dir / "link.raw");
  refused(nrrd("link.nhdr", "encoding: raw\ndata file: link.raw\n"), "outside the header's folder");
  fs::remove(outside);
  // A header that names itself (or a hard link to itself) would have its text read as voxels.
  refused(nrrd("self.nhdr", "encoding: raw\ndata file: self.nhdr\n"), "is the header itself");
  const std::string hard = nrrd("hard.nhdr", "encoding: raw\ndata file: twin.raw\n");
  ASSERT_EQ(::link(hard.c_str(), (dir / "twin.raw").c_str()), 0);
  refused(hard, "is the header itself");
}

TEST_F(Hostile, MetaImageDataFilesOutsideTheFolderAreRefused) {
  const std::string head =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  refused(write("abs.mhd", head + "ElementDataFile = /etc/passwd\n"), "absolute path");
  refused(write("up.mhd", head + "ElementDataFile = ../../etc/passwd\n"), "'..'");
  refused(write("list.mhd", head + "ElementDataFile = LIST\na.raw\n/etc/passwd\n"),
          "absolute path");
  refused(write("self.mhd", head + "ElementDataFile = self.mhd\n" + std::string(24, '\1')),
          "is the header itself");
}

// Found by fuzz_metaimage: a NUL inside a pattern line made MetaIO read a pattern without a
// step, and divide by it (SIGFPE inside vtkmetaio::MetaImage::ReadStream).
TEST_F(Hostile, HeadersWithNulBytesOrPatternsWithoutAStepAreRefused) {
  const std::string head =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  write("slice001.raw", std::string(24, '\1'));
  refused(write("nul.mha",
                head + "ElementDataFile = slice%03d.raw 1  1" + std::string(7, '\0') + "= 1 2\n"),
          "NUL byte");
  // "FORMAT MIN MAX" steps by (MAX - MIN) / slices, here 0; an explicit 0 or a negative step.
  refused(write("nostep.mha", head + "ElementDataFile = slice%03d.raw 1 1\n"),
          "steps from 1 by 0 ((MAX - MIN) / slices)");
  refused(write("zero.mha", head + "ElementDataFile = slice%03d.raw 1 1 0\n"), "steps from 1 by 0");
  refused(write("back.mha", head + "ElementDataFile = slice%03d.raw 2 1 -1\n"), "by -1");
  refused(write("nul.vtk", std::string("# vtk DataFile Version 3.0\nx\nBINARY\n"
                                       "DATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\n"
                                       "SPACING 1 1 1\nORIGIN 0 0 0\n"
                                       "POINT_DATA 24\nSCALARS l unsigned_char") +
                               '\0' + " 1\nLOOKUP_TABLE default\n" + std::string(24, '\1')),
          "NUL byte");
}

// MetaImage's ways of naming data files, read as MetaIO reads them: what it reads is what was
// checked, and every slice is filled.
TEST_F(Hostile, MetaImagePatternsAndListsAreCheckedByMetaIosRules) {
  const std::string head =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  write("s001.raw", std::string(12, '\1'));
  write("s002.raw", std::string(12, '\2'));
  write("s003.raw", std::string(12, '\3'));
  io::ReadOptions o;
  o.role = io::Role::Labels;
  // FORMAT (1..Z), FORMAT MIN (MIN..MIN+Z-1), FORMAT MIN MAX (step (MAX-MIN)/Z = 1 here),
  // FORMAT MIN MAX STEP, LIST, and the other spellings of LOCAL.
  const std::vector<std::pair<std::string, int>> good = {
      {"ElementDataFile = s%03d.raw\n", 1},
      {"ElementDataFile = s%03d.raw 2\n", 2},
      {"ElementDataFile = s%03d.raw 1 3\n", 1},
      {"ElementDataFile = s%03d.raw 1 3 2\n", 1},
      {"ElementDataFile = LIST\ns002.raw\ns003.raw\n", 2},
      {"ElementDataFile = local\n" + std::string(12, '\1') + std::string(12, '\2'), 1},
  };
  for (std::size_t i = 0; i < good.size(); ++i) {
    const std::string name = "good" + std::to_string(i) + ".mhd";
    const auto v = io::load_volume(write(name, head + good[i].first), o);
    ASSERT_EQ(v.volume.labels.size(), 24u) << name;
    const int first = good[i].second;
    const int second = i == 3 ? 3 : first + 1;  // the step of 2 reads s001 and s003
    EXPECT_EQ(v.volume.labels[0], first) << name;
    EXPECT_EQ(v.volume.labels[23], second) << name;
  }
  // Fewer files than slices: MetaIO would leave the last slice uninitialised.
  refused(write("one.mhd", head + "ElementDataFile = s%03d.raw 3 3 1\n"), "names 1 files for 2");
  refused(write("list1.mhd", head + "ElementDataFile = LIST\ns001.raw\n"), "names 1 of the 2");
  // A last name without its newline is never read by MetaIO.
  refused(write("list2.mhd", head + "ElementDataFile = LIST\ns001.raw\ns002.raw"),
          "names 1 of the 2");
  // Anything that begins with LIST is a list to MetaIO: its names are checked.
  refused(write("listx.mhd", head + "ElementDataFile = LISTS\ns001.raw\n/etc/passwd\n"),
          "absolute path");
  // Found by fuzz_metaimage: MetaIO indexed its arrays by a LIST dimension no int holds.
  refused(write("listbig.mhd", head + "ElementDataFile = LIST 2777777777777\ns001.raw\ns002.raw\n"),
          "is not 0..3");
  refused(write("listneg.mhd", head + "ElementDataFile = LIST -1\ns001.raw\ns002.raw\n"),
          "is not 0..3");
  // LIST 1: files of one row each, as many as the rows of the volume.
  refused(write("list1d.mhd", head + "ElementDataFile = LIST 1\ns001.raw\ns002.raw\n"),
          "names 2 of the 6");
  refused(write("empty.mhd", head + "ElementDataFile = LIST\ns001.raw\n\ns002.raw\n"),
          "empty line");
  // Found by valgrind over the fuzz corpus: MetaIO reads nothing from a LIST of 3-D files.
  refused(write("list3.mhd", head + "ElementDataFile = LIST 3\ns001.raw\n"), "LIST 3");
  // A % anywhere makes a pattern; the conversion must be in its name.
  refused(write("pct.mhd", head + "ElementDataFile = s001.raw %d\n"), "exactly one %");
  // More words: MetaIO would join them into its first word's buffer.
  refused(write("spaces.mhd", head + "ElementDataFile = my s%03d.raw 1 2 1\n"), "spaces");
}

// MetaIO matches its keys case-sensitively and reads the first of two; it says what it
// found wrong on std::cerr, which becomes the one line.
TEST_F(Hostile, MetaImageKeysAreTakenAsMetaIoTakesThem) {
  const std::string z = gzip(std::string(24, '\1'), true);
  const std::string head = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n";
  refused(write("case.mha", head +
                                "ElementType = MET_UCHAR\ncompresseddata = True\n"
                                "CompressedDataSize = " +
                                std::to_string(z.size()) + "\nElementDataFile = LOCAL\n" + z),
          "is not MetaIO's 'CompressedData'");
  refused(write("twice.mha", head +
                                 "DimSize = 1\nElementType = MET_UCHAR\n"
                                 "ElementDataFile = LOCAL\n" +
                                 std::string(24, '\1')),
          "'DimSize' is given twice");
  // Two numbers where MetaIO reads three: it would take "ElementType" for the third.
  refused(write("two.mha", head +
                               "ElementSpacing = 1 12\nElementType = MET_UCHAR\n"
                               "ElementDataFile = LOCAL\n" +
                               std::string(24, '\1')),
          "is not three numbers");
  // A spacing of 0 or below is no grid: -1 was read as 1 mm, with no word (2026-12-25).
  for (const char* key :
       {"ElementSpacing = 1 -1 1", "ElementSpacing = 0 1 1", "ElementSize = 1 1 -2.5"}) {
    refused(
        write("spacing.mha", head + key + "\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                                 std::string(24, '\1')),
        "is not positive");
  }
}

// What MetaIO writes on std::cerr while a StderrCapture lives is kept, not printed; the
// reader turns its first line into the refusal.
TEST(StderrCapture, KeepsWhatMetaIoPrints) {
  ::testing::internal::CaptureStderr();
  std::string first;
  {
    io::StderrCapture capture;
    std::cerr << "\nElementType required and not defined.\nMetaObject: Read: MET_Read Failed\n";
    first = capture.first_line();
  }
  EXPECT_EQ(first, "ElementType required and not defined.");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// --- Uninitialised or short data -------------------------------------------------------------

TEST_F(Hostile, MetaImageWithMissingOrShortDataIsRefused) {
  const std::string head =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  refused(write("pattern.mhd", head + "ElementDataFile = slice%03d.raw 1 2 1\n"), "slice001.raw");
  refused(write("short.mha", head + "ElementDataFile = LOCAL\n" + std::string(10, '\1')),
          "truncated");
  const std::string z = gzip(std::string(24, '\1'), true);
  refused(write("shortz.mha",
                head + "CompressedData = True\nCompressedDataSize = " + std::to_string(z.size()) +
                    "\nElementDataFile = LOCAL\n" + z.substr(0, z.size() / 2)),
          "end early");
  refused(write("nosize.mha", head + "CompressedData = True\nElementDataFile = LOCAL\n" + z),
          "without CompressedDataSize");
  refused(write("channels.mha", head + "ElementNumberOfChannels = 3\nElementDataFile = LOCAL\n" +
                                    std::string(72, '\1')),
          "3 channels");
}

TEST_F(Hostile, LegacyVtkBinaryShorterThanItsHeaderIsRefusedInAnyCase) {
  const std::string head = "# vtk DataFile Version 3.0\nshort\n";
  const std::string rest =
      "DATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 1 1\nORIGIN 0 0 0\n"
      "POINT_DATA 24\nSCALARS labels unsigned_short 1\nLOOKUP_TABLE default\n";
  refused(write("upper.vtk", head + "BINARY\n" + rest + std::string(20, '\1')), "truncated");
  refused(write("lower.vtk", head + "binary\n" + rest + std::string(20, '\1')), "truncated");
  refused(write("ascii.vtk", head + "ASCII\n" + rest + "1 2 3\n"), "truncated");
  refused(write("count.vtk",
                head + "BINARY\n" +
                    "DATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                    "POINT_DATA 25\n"),
          "POINT_DATA 25");
  // vtkStructuredPointsReader needs all three of DIMENSIONS, SPACING and ORIGIN.
  refused(write("nospacing.vtk", head + "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\n"
                                        "ORIGIN 0 0 0\nPOINT_DATA 24\n"),
          "no SPACING");
  // ASCII values VTK cannot parse: its warning (logged to stderr by vtkLogger before any
  // output window sees it) becomes the one line, and nothing is printed raw.
  for (const char* bad : {"x", "nan", "1e400"}) {
    refused(write("junk.vtk", head + "ASCII\n" + rest + "1 2 3 " + bad + std::string(40, ' ') +
                                  " 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24\n"),
            "junk.vtk");
  }
}

// --- Hangs and runaway memory ----------------------------------------------------------------

TEST_F(Hostile, FifosAndDevicesAreRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  refused(fifo("fifo.nrrd"), "a FIFO");
  refused(fifo("fifo.nii"), "a FIFO");
  fifo("data.raw");
  refused(nrrd("fifo.nhdr", "encoding: raw\ndata file: data.raw\n"), "a FIFO");
  const std::string head =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  refused(write("fifo.mhd", head + "ElementDataFile = data.raw\n"), "a FIFO");
  fs::create_symlink("/dev/zero", dir / "zero.raw");
  refused(write("zero.mhd", head + "ElementDataFile = zero.raw\n"), "outside the header's folder");
  fs::create_symlink("/dev/zero", dir / "zero.nrrd");
  refused((dir / "zero.nrrd").string(), "a character device");
  // Colour tables go through the same gate.
  for (const std::string& table : {fifo("fifo.txt"), std::string("/dev/zero")}) {
    try {
      io::read_colour_table(table);
      ADD_FAILURE() << table << " was read as a colour table";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(table), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a regular"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST_F(Hostile, NrrdPatternCountsAreBoundedByTheAxisTheyFill) {
  const auto t0 = std::chrono::steady_clock::now();
  refused(nrrd("count.nhdr", "encoding: raw\ndata file: x%d.raw 0 2147483647 1\n"), "names");
  refused(nrrd("many.nhdr", "encoding: raw\ndata file: x%d.raw 0 9 1\n"), "10 data files for 2");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST_F(Hostile, CompressionBombsWithABrokenTailAreRefusedBeforeAllocating) {
  // 256 MiB of zeros squeezed into about 250 KB, the stream cut before its end.
  const std::size_t size = std::size_t{256} << 20;
  const std::string zipped = gzip_zeros("", size);
  const std::string broken = zipped.substr(0, zipped.size() - 64);
  Nii n;
  n.dims[0] = 1024;
  n.dims[1] = 1024;
  n.dims[2] = 256;
  n.datatype = 2;
  n.bitpix = 8;
  n.data_bytes = 0;
  const std::string nz = gzip_zeros(n.bytes(), size);
  const double before = peak_mib();
  refused(write("bomb.nrrd",
                "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 1024 1024 256\n"
                "encoding: gzip\n\n" +
                    broken),
          "end early");
  refused(write("bomb.nii.gz", nz.substr(0, nz.size() - 64)), "end early");
  // A VTK XML file: one zlib block declared as 256 MiB of voxels, its tail cut off.
  const std::string block = gzip_zeros("", size, true);
  const std::string cut = block.substr(0, block.size() - 64);
  std::string header(4 * 8, '\0');
  const std::uint64_t h[4] = {1, size, size, cut.size()};
  std::memcpy(header.data(), h, sizeof h);
  refused(write("bomb.vti",
                "<VTKFile type='ImageData' version='1.0' byte_order='LittleEndian' "
                "header_type='UInt64' compressor='vtkZLibDataCompressor'>\n"
                "<ImageData WholeExtent='0 1023 0 1023 0 255' Origin='0 0 0' Spacing='1 1 1'>\n"
                "<Piece Extent='0 1023 0 1023 0 255'><PointData Scalars='s'>\n"
                "<DataArray type='UInt8' Name='s' format='appended' offset='0'/>\n"
                "</PointData></Piece></ImageData>\n<AppendedData encoding='raw'>\n_" +
                    header + cut + "\n</AppendedData></VTKFile>\n"),
          "end early");
  // Inflation runs in 256 KiB chunks; the buffers a refused read makes stay a few MiB.
  EXPECT_LT(peak_mib() - before, 64.0) << "peak grew from " << before << " MiB";
}

TEST_F(Hostile, SmallFilesClaimingGigabytesAllocateNothing) {
  const double before = peak_mib();
  // 2048 x 1024 x 1024 float32: 8 GiB, within the voxel limit, in a few hundred bytes.
  refused(write("huge.mha",
                "ObjectType = Image\nNDims = 3\nDimSize = 2048 1024 1024\n"
                "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n" +
                    std::string(100, '\1')),
          "truncated");
  refused(
      write("huge.vti",
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
            "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            "<ImageData WholeExtent=\"0 2047 0 1023 0 1023\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
            "<Piece Extent=\"0 2047 0 1023 0 1023\"><PointData Scalars=\"s\">\n"
            "<DataArray type=\"Float32\" Name=\"s\" format=\"appended\" offset=\"0\"/>\n"
            "</PointData></Piece></ImageData>\n<AppendedData encoding=\"raw\">\n_" +
                std::string(16, '\1') + "\n</AppendedData></VTKFile>\n"),
      "declares");
  Nii n;
  n.dims[0] = 2048;
  n.dims[1] = 1024;
  n.dims[2] = 1024;
  n.datatype = 16;
  n.bitpix = 32;
  n.data_bytes = 100;
  refused(write("huge.nii.gz", gzip(n.bytes())), "end early");
  refused(write("huge.nii", n.bytes()), "truncated");
  EXPECT_LT(peak_mib() - before, 64.0) << "peak grew from " << before << " MiB";
}

// --- Wrong answers ---------------------------------------------------------------------------

TEST_F(Hostile, NiftiHeadersThatLieAreRefused) {
  Nii n;
  n.vox_offset = 0.0f;  // the header's own bytes would become voxels
  refused(write("offset0.nii", n.bytes()), "vox_offset");
  n = Nii{};
  n.datatype = 128;  // RGB24
  n.bitpix = 24;
  refused(write("rgb.nii", n.bytes()), "RGB");
  n = Nii{};
  n.sizeof_hdr = 349;
  refused(write("hdr.nii", n.bytes()), "sizeof_hdr is 349");
  n = Nii{};
  n.vox_offset = 352.5f;
  refused(write("frac.nii", n.bytes()), "vox_offset");
}

TEST_F(Hostile, Bzip2AtItsRealRatioIsRead) {
  // A 256^3 label map, one sphere: bzip2 takes it to a few hundred bytes (far past any
  // ratio cap a reader might impose), and it must load.
  const int n = 256;
  std::string labels(static_cast<std::size_t>(n) * n * n, '\0');
  for (int z = 96; z < 160; ++z)
    for (int y = 96; y < 160; ++y)
      for (int x = 96; x < 160; ++x) labels[static_cast<std::size_t>(x + n * (y + n * z))] = 1;
  const std::string packed = bzip2(labels);
  ASSERT_LT(packed.size(), 2000u);
  const std::string path = write("tiny.nrrd",
                                 "NRRD0004\ntype: unsigned char\ndimension: 3\n"
                                 "sizes: 256 256 256\nencoding: bzip2\n\n" +
                                     packed);
  io::ReadOptions o;
  o.role = io::Role::Labels;
  const auto v = io::load_volume(path, o);
  std::size_t ones = 0;
  for (auto l : v.volume.labels) ones += l == 1 ? 1 : 0;
  EXPECT_EQ(ones, std::size_t{64} * 64 * 64);
  // The same data with a byte too many is a lie about the size.
  const std::string more = bzip2(labels + std::string(1, '\0'));
  refused(write("more.nrrd",
                "NRRD0004\ntype: unsigned char\ndimension: 3\n"
                "sizes: 256 256 256\nencoding: bzip2\n\n" +
                    more),
          "more than");
}

TEST_F(Hostile, VtiWithSingleQuotedAttributesIsRead) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(4, 3, 2);
  vtkNew<vtkUnsignedShortArray> a;
  a->SetName("labels");
  a->SetNumberOfTuples(24);
  for (vtkIdType i = 0; i < 24; ++i) a->SetValue(i, static_cast<unsigned short>(i % 3));
  image->GetPointData()->SetScalars(a);
  for (int mode : {0, 1, 2}) {  // ascii, binary (inline base64), appended (compressed)
    const std::string name = "q" + std::to_string(mode) + ".vti";
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(image);
    w->SetFileName((dir / name).string().c_str());
    if (mode == 0) w->SetDataModeToAscii();
    if (mode == 1) w->SetDataModeToBinary();
    if (mode == 2) w->SetDataModeToAppended();
    ASSERT_EQ(w->Write(), 1);
    std::ifstream in(dir / name, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto end = mode == 2 ? text.find("<AppendedData") : text.size();
    for (std::size_t i = 0; i < end; ++i) text[i] = text[i] == '"' ? '\'' : text[i];
    const std::string path = write(name, text);
    io::ReadOptions o;
    o.role = io::Role::Labels;
    const auto v = io::load_volume(path, o);
    ASSERT_EQ(v.volume.labels.size(), 24u) << name;
    for (std::size_t i = 0; i < 24; ++i) EXPECT_EQ(v.volume.labels[i], i % 3) << name;
    // Cut the file short: refused (with whichever fault comes first), never half a volume.
    refused(write("cut" + name, text.substr(0, text.size() * 3 / 4)), "cut" + name);
  }
}

// --- Messages --------------------------------------------------------------------------------

TEST_F(Hostile, EveryFaultNamesTheFileInOneLine) {
  // No std::stoll text, no raw bsr_core message, no VTK executive block.
  refused(write("stoll.vti",
                "<VTKFile type='ImageData'><ImageData WholeExtent='0 "
                "99999999999999999999 0 1 0 1'>"),
          "WholeExtent");
  refused(write("wide.nrrd",
                "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 70000 1 1\n"
                "encoding: raw\n\n" +
                    std::string(70000, '\1')),
          "dimension x is 70000");
  Nii n;
  n.data_bytes = 3;
  refused(write("vtk.nii", n.bytes()), "truncated");
}

}  // namespace
}  // namespace bsr::test
