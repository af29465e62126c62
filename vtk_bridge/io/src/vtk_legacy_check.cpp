// Legacy VTK STRUCTURED_POINTS headers checked by vtkDataReader's rules.
#include "internal/vtk_formats.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace bsr::io::detail {

// --- VTK legacy ---------------------------------------------------------------------------

namespace {

std::size_t legacy_type_size(const std::string& t) {
  if (t == "unsigned_char" || t == "char" || t == "signed_char") return 1;
  if (t == "unsigned_short" || t == "short") return 2;
  if (t == "unsigned_int" || t == "int" || t == "float") return 4;
  if (t == "unsigned_long" || t == "long" || t == "double" || t == "vtktypeint64" ||
      t == "vtktypeuint64") {
    return 8;
  }
  return 0;
}

// Whitespace-separated words with where each ends, and line ends, as vtkDataReader reads.
// The header's words and lines. vtkDataReader compares its keywords as C strings, so a NUL
// in the header would make it read another header than this one: refused where it is met.
struct Tokens {
  const std::string& text;
  const std::string& path;
  std::size_t pos = 0;
  std::string checked(std::string s) const {
    if (s.find('\0') != std::string::npos) fail(path, "the header holds a NUL byte");
    return s;
  }
  std::string next() {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    const std::size_t b = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    return checked(text.substr(b, pos - b));
  }
  std::string line() {
    const auto e = text.find('\n', pos);
    std::string l = text.substr(pos, (e == std::string::npos ? text.size() : e) - pos);
    pos = e == std::string::npos ? text.size() : e + 1;
    return checked(std::move(l));
  }
};

}  // namespace

void check_vtk_legacy(const File& file, const ReadOptions& options) {
  const std::string& path = file.path();
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), 65536)), '\0');
  head.resize(file.read_at(0, head.data(), head.size()));
  Tokens t{head, path};
  const std::string first = t.line();
  if (first.rfind("# vtk DataFile Version", 0) != 0) fail(path, "not a VTK legacy file");
  t.line();  // the title
  const std::string mode = lower(t.next());
  if (mode != "ascii" && mode != "binary")
    fail(path, "third line is " + quote(mode) + ", not ASCII or BINARY");
  const bool binary = mode == "binary";
  if (lower(t.next()) != "dataset") fail(path, "no DATASET after the header");
  const std::string kind = lower(t.next());
  if (kind != "structured_points") {
    fail(path, "holds a " + quote(kind) + " data set, not STRUCTURED_POINTS (an image)");
  }
  long long d[3] = {0, 0, 0};
  bool have_dims = false, have_spacing = false, have_origin = false;
  for (;;) {
    const std::string key = lower(t.next());
    if (key.empty()) fail(path, "the header ends before POINT_DATA");
    if (key == "dimensions") {
      for (auto& x : d) x = whole(path, t.next(), "DIMENSIONS");
      have_dims = true;
    } else if (key == "spacing" || key == "aspect_ratio" || key == "origin") {
      for (int i = 0; i < 3; ++i) real(path, t.next(), "SPACING/ORIGIN");
      (key == "origin" ? have_origin : have_spacing) = true;
    } else if (key == "point_data") {
      break;
    } else if (key == "field" || key == "cell_data") {
      fail(path, quote(key) + " before POINT_DATA; only an image's point scalars are read");
    } else {
      fail(path, "unknown keyword " + quote(key) + " in the STRUCTURED_POINTS header");
    }
  }
  // vtkStructuredPointsReader refuses a header without all three ("Not all meta data was
  // read"): said here in words.
  for (const auto& [have, key] :
       {std::pair{have_dims, "DIMENSIONS"}, std::pair{have_spacing, "SPACING"},
        std::pair{have_origin, "ORIGIN"}}) {
    if (!have) {
      fail(path, std::string("no ") + key +
                     " in the header (VTK's reader needs DIMENSIONS, SPACING and ORIGIN)");
    }
  }
  const std::uint64_t n = checked_count(path, d, options);
  const long long points = whole(path, t.next(), "POINT_DATA");
  if (points < 0 || static_cast<std::uint64_t>(points) != n) {
    fail(path, "POINT_DATA " + std::to_string(points) + " is not the " + std::to_string(n) +
                   " points of its DIMENSIONS");
  }
  const std::string attribute = lower(t.next());
  std::size_t value_bytes = 0;
  long long components = 1;
  if (attribute == "scalars") {
    t.next();  // name
    const std::string type = lower(t.next());
    value_bytes = legacy_type_size(type);
    if (value_bytes == 0) fail(path, "SCALARS type " + quote(type) + " is not read");
    // An optional component count, then LOOKUP_TABLE NAME.
    std::string w = lower(t.next());
    if (w != "lookup_table") {
      components = whole(path, w, "SCALARS components");
      w = lower(t.next());
    }
    if (w != "lookup_table") fail(path, "SCALARS are not followed by LOOKUP_TABLE");
    t.next();
  } else if (attribute == "color_scalars") {
    t.next();
    components = whole(path, t.next(), "COLOR_SCALARS components");
    value_bytes = 1;
  } else {
    fail(path, "the point data are " + quote(attribute) + ", not SCALARS or COLOR_SCALARS");
  }
  if (components < 1 || components > 4) {
    fail(path, std::to_string(components) + " components a point; 1 to 4 are read");
  }
  // The data begin after the end of this line.
  t.line();
  const std::uint64_t start = t.pos;
  if (start >= head.size() && head.size() == 65536) fail(path, "the header is longer than 64 KiB");
  const std::uint64_t values = n * static_cast<std::uint64_t>(components);
  check_allocation(path, values * std::max<std::uint64_t>(value_bytes, 1) + 4 * n);
  const std::uint64_t left = file.size() > start ? file.size() - start : 0;
  if (binary) {
    const std::uint64_t needed = values * value_bytes;
    if (left < needed) {
      fail(path, "holds " + std::to_string(left) + " bytes of binary data, its " +
                     std::to_string(n) + " voxels need " + std::to_string(needed) +
                     " (truncated?)");
    }
  } else if (left < 2 * values - 1) {  // a character and a separator a value
    fail(path, "is too short for " + std::to_string(values) + " ASCII values (truncated?)");
  }
}

}  // namespace bsr::io::detail
