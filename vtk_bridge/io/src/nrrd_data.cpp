// NRRD data read from checked files (internal/nrrd_data.hpp).
#include "internal/nrrd_data.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

#include "bsr_io/inflate.hpp"
#include "internal/reader_support.hpp"

namespace bsr::io::detail {

namespace {

// Skips `lines` lines from `offset` (Teem's "line skip").
std::uint64_t skip_lines(const File& f, std::uint64_t offset, long lines) {
  char buf[65536];
  while (lines > 0) {
    const std::size_t got = f.read_at(offset, buf, sizeof buf);
    if (got == 0) fail(f.path(), "ends before the lines 'line skip' skips");
    std::size_t i = 0;
    for (; i < got && lines > 0; ++i) lines -= buf[i] == '\n' ? 1 : 0;
    offset += i;
  }
  return offset;
}

// ASCII values (separated by white space or commas), parsed as doubles and stored as T.
template <typename T>
void read_ascii(const File& f, std::uint64_t offset, std::size_t n, unsigned char* dst) {
  std::string token;
  std::size_t done = 0;
  char buf[65536];
  auto flush = [&] {
    if (token.empty()) return;
    if (done == n) fail(f.path(), "holds more ASCII values than the header's " + std::to_string(n));
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (*end != '\0') fail(f.path(), "ASCII value " + quote(token) + " is not a number");
    if (std::is_integral_v<T> &&
        (!(x >= static_cast<double>(std::numeric_limits<T>::lowest())) ||
         !(x <= static_cast<double>(std::numeric_limits<T>::max())) || x != std::floor(x))) {
      fail(f.path(), "ASCII value " + quote(token) + " does not fit the header's type");
    }
    const T v = static_cast<T>(x);
    std::memcpy(dst + done * sizeof(T), &v, sizeof(T));
    ++done;
    token.clear();
  };
  for (;;) {
    const std::size_t got = f.read_at(offset, buf, sizeof buf);
    if (got == 0) break;
    offset += got;
    for (std::size_t i = 0; i < got; ++i) {
      const char c = buf[i];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',') {
        flush();
      } else {
        token += c;
        if (token.size() > 64) fail(f.path(), "ASCII value " + quote(token) + " is too long");
      }
    }
  }
  flush();
  if (done != n) {
    fail(f.path(), "holds " + std::to_string(done) + " ASCII values, the header declares " +
                       std::to_string(n) + " (truncated?)");
  }
}

void read_hex(const File& f, std::uint64_t offset, std::size_t bytes, unsigned char* dst) {
  char buf[65536];
  std::size_t done = 0;
  int high = -1;
  for (;;) {
    const std::size_t got = f.read_at(offset, buf, sizeof buf);
    if (got == 0) break;
    offset += got;
    for (std::size_t i = 0; i < got; ++i) {
      const auto c = static_cast<unsigned char>(buf[i]);
      if (std::isspace(c)) continue;
      if (!std::isxdigit(c))
        fail(f.path(), "hex data hold " + quote(std::string(1, static_cast<char>(c))));
      const int v = std::isdigit(c) ? c - '0' : std::tolower(c) - 'a' + 10;
      if (high < 0) {
        high = v;
        continue;
      }
      if (done == bytes) fail(f.path(), "holds more hex data than the header declares");
      dst[done++] = static_cast<unsigned char>(high * 16 + v);
      high = -1;
    }
  }
  if (done != bytes || high >= 0) {
    fail(f.path(), "holds " + std::to_string(done) + " bytes of hex data, the header declares " +
                       std::to_string(bytes) + " (truncated?)");
  }
}

template <typename F>
void with_type(int type, F&& f) {
  switch (type) {
    case nrrdTypeChar:
      f(static_cast<signed char*>(nullptr));
      break;
    case nrrdTypeUChar:
      f(static_cast<unsigned char*>(nullptr));
      break;
    case nrrdTypeShort:
      f(static_cast<short*>(nullptr));
      break;
    case nrrdTypeUShort:
      f(static_cast<unsigned short*>(nullptr));
      break;
    case nrrdTypeInt:
      f(static_cast<int*>(nullptr));
      break;
    case nrrdTypeUInt:
      f(static_cast<unsigned int*>(nullptr));
      break;
    case nrrdTypeFloat:
      f(static_cast<float*>(nullptr));
      break;
    case nrrdTypeDouble:
      f(static_cast<double*>(nullptr));
      break;
    default:
      break;
  }
}

}  // namespace

// The whole array: every data file's share, in order. Sizes are proven before the buffer is
// allocated: raw and text data against the file sizes, compressed data by inflating them once
// without keeping the output.
std::vector<unsigned char> read_nrrd_data(const std::string& path, const NrrdIoState* nio, int type,
                                          std::vector<DataFile>& files, std::uint64_t elements) {
  const std::string enc = lower(nio->encoding ? nio->encoding->name : "");
  const std::size_t size = nrrdTypeSize[type];
  const std::uint64_t per_file_elements = elements / files.size();
  const std::uint64_t per_file = per_file_elements * size;
  const long byte_skip = nio->byteSkip;
  const long line_skip = static_cast<long>(nio->lineSkip);
  const bool compressed = enc == "gzip" || enc == "bzip2";
  if (enc != "raw" && enc != "ascii" && enc != "hex" && !compressed) {
    fail(path, "encoding " + quote(enc) + " is not read (raw, ascii, hex, gzip, bzip2)");
  }
  if (byte_skip < -1) fail(path, "byte skip " + std::to_string(byte_skip) + " is negative");
  if (byte_skip == -1 && enc != "raw") fail(path, "byte skip -1 needs raw encoding");
  const Codec codec = enc == "bzip2" ? Codec::Bzip2 : Codec::Gzip;
  std::vector<std::uint64_t> start(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    DataFile& d = files[i];
    std::uint64_t at = skip_lines(d.file, d.offset, line_skip);
    const std::uint64_t have = d.file.size() >= at ? d.file.size() - at : 0;
    if (enc == "raw") {
      if (byte_skip == -1) {
        if (have < per_file)
          at = d.file.size() + 1;  // refused just below
        else
          at = d.file.size() - per_file;
      } else {
        at += static_cast<std::uint64_t>(byte_skip);
      }
      const std::uint64_t left = d.file.size() >= at ? d.file.size() - at : 0;
      if (left < per_file) {
        const std::string whose = d.file.path() == path ? "the header" : "its header " + path;
        fail(d.file.path(), "holds " + std::to_string(left) + " bytes of raw data, " + whose +
                                " needs " + std::to_string(per_file) + " bytes (truncated?)");
      }
    } else if (enc == "ascii") {
      if (have < per_file_elements) {  // at least a character a value
        fail(d.file.path(),
             "is too short for " + std::to_string(per_file_elements) + " ASCII values");
      }
      at += static_cast<std::uint64_t>(byte_skip);
    } else if (enc == "hex") {
      at += static_cast<std::uint64_t>(byte_skip);
      if (have < 2 * per_file)
        fail(d.file.path(), "is too short for " + std::to_string(per_file) + " bytes of hex data");
    } else {
      inflate_file(d.file, at, UINT64_MAX, codec, static_cast<std::uint64_t>(byte_skip) + per_file,
                   nullptr, compressed && codec == Codec::Bzip2 ? "bzip2 data" : "gzip data");
    }
    start[i] = at;
  }
  check_allocation(path, elements * size);
  std::vector<unsigned char> data(static_cast<std::size_t>(elements * size));
  for (std::size_t i = 0; i < files.size(); ++i) {
    unsigned char* dst = data.data() + i * per_file;
    const File& f = files[i].file;
    if (enc == "raw") {
      f.read_exact(start[i], dst, static_cast<std::size_t>(per_file));
    } else if (enc == "ascii") {
      with_type(type, [&](auto* tag) {
        read_ascii<std::remove_pointer_t<decltype(tag)>>(f, start[i], per_file_elements, dst);
      });
    } else if (enc == "hex") {
      read_hex(f, start[i], static_cast<std::size_t>(per_file), dst);
    } else {
      std::uint64_t skipped = 0, written = 0;
      inflate_file(
          f, start[i], UINT64_MAX, codec, static_cast<std::uint64_t>(byte_skip) + per_file,
          [&](const unsigned char* p, std::size_t n) {
            const std::uint64_t skip =
                std::min<std::uint64_t>(n, static_cast<std::uint64_t>(byte_skip) - skipped);
            skipped += skip;
            std::memcpy(dst + written, p + skip, n - skip);
            written += n - skip;
          },
          "compressed data");
    }
  }
  // Binary data in the other byte order are swapped in place (text is in numbers already).
  if (size > 1 && enc != "ascii" && nio->endian != airMyEndian() &&
      nio->endian != airEndianUnknown) {
    for (std::size_t i = 0; i < data.size(); i += size)
      std::reverse(data.begin() + static_cast<long>(i), data.begin() + static_cast<long>(i + size));
  }
  return data;
}

}  // namespace bsr::io::detail
