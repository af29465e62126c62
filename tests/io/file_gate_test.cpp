// The file gate (bsr_io/file_gate.hpp) and chunked inflation (bsr_io/inflate.hpp) on their
// own: what any reader built on them inherits.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/inflate.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

class Gate : public BadFiles {
 protected:
  template <typename F>
  std::string error_of(F&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return {};
  }
};

TEST_F(Gate, OnlyRegularFilesOpen) {
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { io::File::open(fifo, "session"); }).find(fifo + ": is a FIFO"),
            std::string::npos);
  EXPECT_NE(error_of([&] { io::File::open("/dev/zero", "pose log"); }).find("a character device"),
            std::string::npos);
  EXPECT_NE(error_of([&] { io::File::open(dir.string(), "preset"); }).find("a directory"),
            std::string::npos);
  fs::create_symlink("/dev/zero", dir / "zero");
  EXPECT_NE(error_of([&] {
              io::read_text_file((dir / "zero").string(), "session");
            }).find("a character device"),
            std::string::npos);
  const std::string ok = write("ok.txt", "hello");
  EXPECT_EQ(io::read_text_file(ok, "text"), "hello");
  // A link to a regular file is followed.
  fs::create_symlink(ok, dir / "link.txt");
  EXPECT_EQ(io::read_text_file((dir / "link.txt").string(), "text"), "hello");
}

TEST_F(Gate, TextFilesAreBoundedByKind) {
  const std::string big = write("big.json", std::string(5000, ' '));
  const std::string e = error_of([&] { io::read_text_file(big, "session", 4096); });
  EXPECT_NE(e.find("more than the 4096"), std::string::npos) << e;
  EXPECT_NE(e.find(big), std::string::npos) << e;
}

TEST_F(Gate, DataFilesStayInTheHeadersFolder) {
  const std::string header = write("h.nhdr", "x");
  write("d.raw", "data");
  fs::create_directories(dir / "sub");
  write("sub/e.raw", "data");
  EXPECT_EQ(io::open_beside(header, "d.raw", "data file").size(), 4u);
  EXPECT_EQ(io::open_beside(header, "sub/e.raw", "data file").size(), 4u);
  EXPECT_NE(error_of([&] { io::open_beside(header, "/etc/passwd", "data file"); }).find("absolute"),
            std::string::npos);
  EXPECT_NE(error_of([&] { io::open_beside(header, "sub/../../x", "data file"); }).find("'..'"),
            std::string::npos);
  fs::create_symlink("/etc/passwd", dir / "passwd");
  EXPECT_NE(error_of([&] { io::open_beside(header, "passwd", "data file"); }).find("outside"),
            std::string::npos);
  // A folder link inside that leads out is caught the same way.
  fs::create_directory_symlink("/etc", dir / "etc");
  EXPECT_NE(error_of([&] { io::open_beside(header, "etc/passwd", "data file"); }).find("outside"),
            std::string::npos);
}

TEST_F(Gate, LinesAreBoundedAndMemoryStaysWithOneLine) {
  const std::string path = write("log.csv", "a\r\nbb\n" + std::string(5000, 'x') + "\nc\n");
  io::LineReader in(path, "pose log");
  std::string line;
  ASSERT_TRUE(in.next(line));
  EXPECT_EQ(line, "a");
  ASSERT_TRUE(in.next(line));
  EXPECT_EQ(line, "bb");
  const std::string e = error_of([&] { in.next(line); });
  EXPECT_NE(e.find(path + ": line 3 is longer than 4096 bytes"), std::string::npos) << e;
  EXPECT_LT(e.size(), path.size() + 100);
}

TEST_F(Gate, JsonNestingIsLimitedBeforeAnythingRecurses) {
  std::string deep(100000, '[');
  deep += std::string(100000, ']');
  const std::string e = error_of([&] { io::parse_json(deep, "s.json", "session"); });
  EXPECT_NE(e.find("s.json: the session nests deeper than 64 levels"), std::string::npos) << e;
  std::string ok(60, '[');
  ok += std::string(60, ']');
  EXPECT_NO_THROW(io::parse_json(ok, "s.json", "session"));
  // nlohmann's out-of-range numbers come out as one line naming the file, no exception id.
  const std::string big = error_of([&] { io::parse_json("[1e999]", "n.json", "preset"); });
  EXPECT_NE(big.find("n.json: not a valid preset"), std::string::npos) << big;
  EXPECT_EQ(big.find("json.exception"), std::string::npos) << big;
  EXPECT_NE(error_of([&] { io::parse_json("{\"a\": ", "t.json", "preset"); }).find("ends early"),
            std::string::npos);
}

TEST_F(Gate, QuotedValuesAreCut) {
  EXPECT_EQ(io::quote("abc"), "'abc'");
  EXPECT_EQ(io::quote(std::string(200, 'y'), 80), "'" + std::string(80, 'y') + "'...");
  EXPECT_EQ(io::quote("a\nb"), "'a?b'");
}

TEST_F(Gate, InflationIsExactInBothDirections) {
  const std::string data(100000, 'q');
  std::string z(compressBound(data.size()), '\0');
  uLongf n = z.size();
  compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(data.data()),
            data.size(), 9);
  z.resize(n);
  const auto* p = reinterpret_cast<const unsigned char*>(z.data());
  std::string out;
  io::inflate_buffer(
      p, z.size(), io::Codec::Zlib, data.size(),
      [&](const unsigned char* d, std::size_t k) {
        out.append(reinterpret_cast<const char*>(d), k);
      },
      "x", "zlib data");
  EXPECT_EQ(out, data);
  EXPECT_NE(error_of([&] {
              io::inflate_buffer(p, z.size(), io::Codec::Zlib, data.size() - 1, nullptr, "x",
                                 "zlib data");
            }).find("more than"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              io::inflate_buffer(p, z.size(), io::Codec::Zlib, data.size() + 1, nullptr, "x",
                                 "zlib data");
            }).find("end early"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              io::inflate_buffer(p, z.size() / 2, io::Codec::Zlib, data.size(), nullptr, "x",
                                 "zlib data");
            }).find("end early"),
            std::string::npos);
}

}  // namespace
}  // namespace bsr::test
