#include "internal/vtk_formats.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "bsr/error.hpp"
#include "bsr_io/inflate.hpp"

namespace bsr::io::detail {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A whole number of a header, or a failure naming the field: no std::stoll exceptions, no
// silent wrap-around.
long long whole(const std::string& path, const std::string& text, const char* field) {
  // The whole text must be the number: a NUL inside it would end a C string early (MetaIO
  // reads its values as C strings), so the end is compared with the text's own length.
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    fail(path, std::string(field) + " " + quote(text) + " is not a whole number");
  }
  return v;
}

double real(const std::string& path, const std::string& text, const char* field) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    fail(path, std::string(field) + " " + quote(text) + " is not a finite number");
  }
  return v;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// --- NIfTI --------------------------------------------------------------------------------

struct Bytes {
  const unsigned char* p;
  bool swap;
  template <typename T>
  T at(std::size_t offset) const {
    T v;
    unsigned char b[sizeof(T)];
    std::memcpy(b, p + offset, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

// The bytes a datatype's voxel takes, 0 for a datatype no label map or intensity has.
int nifti_bytes(int datatype) {
  switch (datatype) {
    case 2:    // uint8
    case 256:  // int8
      return 1;
    case 4:    // int16
    case 512:  // uint16
      return 2;
    case 8:    // int32
    case 768:  // uint32
    case 16:   // float32
      return 4;
    case 64:  // float64
      return 8;
    default:
      return 0;
  }
}

std::string first_bytes_inflated(const File& f, std::size_t n) {
  std::string out;
  try {
    inflate_file(
        f, 0, UINT64_MAX, Codec::Gzip, UINT64_MAX,
        [&](const unsigned char* p, std::size_t k) {
          out.append(reinterpret_cast<const char*>(p), std::min(k, n - out.size()));
          if (out.size() >= n) throw std::length_error("enough");
        },
        "gzip data");
  } catch (const std::length_error&) {
  }
  return out;
}

}  // namespace

std::uint64_t checked_count(const std::string& path, const long long d[3],
                            const ReadOptions& options) {
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0) {
      fail(path,
           "dimension " + std::to_string(a) + " is " + std::to_string(d[a]) + ", must be positive");
    }
    if (__builtin_mul_overflow(n, static_cast<std::uint64_t>(d[a]), &n))
      fail(path, "sizes overflow");
  }
  if (n > options.max_voxels) {
    fail(path,
         std::to_string(n) + " voxels is over the limit of " + std::to_string(options.max_voxels));
  }
  return n;
}

NiftiInfo check_nifti(const File& file, bool gzip, const ReadOptions& options) {
  const std::string& path = file.path();
  std::string head;
  if (gzip) {
    head = first_bytes_inflated(file, 544);
  } else {
    head.resize(544);
    head.resize(file.read_at(0, head.data(), head.size()));
  }
  if (head.size() < 348)
    fail(path, "is too short for a NIfTI header (" + std::to_string(head.size()) + " bytes)");
  const auto* p = reinterpret_cast<const unsigned char*>(head.data());
  NiftiInfo info;
  std::int32_t hs;
  std::memcpy(&hs, p, 4);
  bool swap = false;
  if (hs != 348 && hs != 540) {
    swap = true;
    hs = static_cast<std::int32_t>(__builtin_bswap32(static_cast<std::uint32_t>(hs)));
    if (hs != 348 && hs != 540) {
      std::int32_t raw;
      std::memcpy(&raw, p, 4);
      fail(path, "sizeof_hdr is " + std::to_string(raw) + ", not 348 (NIfTI-1) or 540 (NIfTI-2)");
    }
  }
  const Bytes b{p, swap};
  double pixdim[8];
  double quatern[6] = {}, srow[12] = {};
  int qform = 0, sform = 0;
  double slope = 0, inter = 0;
  double vox_offset = 0;
  if (hs == 348) {
    if (std::memcmp(p + 344, "n+1\0", 4) != 0) {
      fail(path, std::memcmp(p + 344, "ni1\0", 4) == 0
                     ? "is the header of a .hdr/.img pair (magic ni1); a .nii holds its data (n+1)"
                     : "has no NIfTI-1 magic 'n+1'");
    }
    for (int i = 0; i < 8; ++i) info.dim[i] = b.at<std::int16_t>(40 + 2 * i);
    info.datatype = b.at<std::int16_t>(70);
    info.bitpix = b.at<std::int16_t>(72);
    for (int i = 0; i < 8; ++i) pixdim[i] = b.at<float>(76 + 4 * i);
    vox_offset = b.at<float>(108);
    slope = b.at<float>(112);
    inter = b.at<float>(116);
    qform = b.at<std::int16_t>(252);
    sform = b.at<std::int16_t>(254);
    for (int i = 0; i < 6; ++i) quatern[i] = b.at<float>(256 + 4 * i);
    for (int i = 0; i < 12; ++i) srow[i] = b.at<float>(280 + 4 * i);
  } else {
    if (head.size() < 540) fail(path, "is too short for a NIfTI-2 header");
    if (std::memcmp(p + 4, "n+2\0", 4) != 0) fail(path, "has no NIfTI-2 magic 'n+2'");
    info.version = 2;
    info.datatype = b.at<std::int16_t>(12);
    info.bitpix = b.at<std::int16_t>(14);
    for (int i = 0; i < 8; ++i) info.dim[i] = b.at<std::int64_t>(16 + 8 * i);
    for (int i = 0; i < 8; ++i) pixdim[i] = b.at<double>(104 + 8 * i);
    const std::int64_t off = b.at<std::int64_t>(168);
    vox_offset = static_cast<double>(off);
    slope = b.at<double>(176);
    inter = b.at<double>(184);
    qform = b.at<std::int32_t>(344);
    sform = b.at<std::int32_t>(348);
    for (int i = 0; i < 6; ++i) quatern[i] = b.at<double>(352 + 8 * i);
    for (int i = 0; i < 12; ++i) srow[i] = b.at<double>(400 + 8 * i);
  }
  const std::int64_t nd = info.dim[0];
  if (nd < 1 || nd > 7) fail(path, "dim[0] is " + std::to_string(nd) + ", must be 1..7");
  if (nd < 3) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
  for (int a = 1; a <= nd; ++a) {
    if (info.dim[a] <= 0) {
      fail(path, "dim[" + std::to_string(a) + "] is " + std::to_string(info.dim[a]) +
                     ", must be positive");
    }
  }
  for (int a = 4; a <= nd; ++a) {
    if (info.dim[a] != 1) {
      fail(path, "has " + std::to_string(info.dim[a]) + " samples along dimension " +
                     std::to_string(a) + "; only single 3D volumes are read");
    }
  }
  const int bytes = nifti_bytes(info.datatype);
  if (info.datatype == 128 || info.datatype == 2304) {
    fail(path, std::string("holds ") + (info.datatype == 128 ? "RGB" : "RGBA") +
                   " colours (datatype " + std::to_string(info.datatype) +
                   "); a label map or intensity image has one value a voxel");
  }
  if (bytes == 0) {
    fail(
        path,
        "datatype " + std::to_string(info.datatype) +
            " is not one a label map or intensity image has (8-32 bit integers, float32, float64)");
  }
  if (info.bitpix != 8 * bytes) {
    fail(path, "bitpix " + std::to_string(info.bitpix) + " does not match datatype " +
                   std::to_string(info.datatype) + " (" + std::to_string(8 * bytes) + " bits)");
  }
  const long long d[3] = {info.dim[1], info.dim[2], info.dim[3]};
  const std::uint64_t n = checked_count(path, d, options);
  const std::uint64_t min_offset = hs == 348 ? 352 : 544;
  if (!std::isfinite(vox_offset) || vox_offset < static_cast<double>(min_offset) ||
      vox_offset != std::floor(vox_offset) || vox_offset > 1e15) {
    fail(path, "vox_offset " + std::to_string(vox_offset) + " is not a whole number of at least " +
                   std::to_string(min_offset) + " (the header and its extension flag)");
  }
  info.vox_offset = static_cast<std::uint64_t>(vox_offset);
  info.total_bytes = info.vox_offset + n * static_cast<std::uint64_t>(bytes);
  // VTK's array and this reader's copy of it as labels or intensities.
  check_allocation(path, n * static_cast<std::uint64_t>(bytes + 4));
  for (int a = 1; a <= 3; ++a) {
    if (!(std::isfinite(pixdim[a]) && pixdim[a] != 0.0)) {
      fail(path, "pixdim[" + std::to_string(a) + "] is " + std::to_string(pixdim[a]) +
                     ", must be finite and non-zero");
    }
  }
  if (!std::isfinite(pixdim[0])) fail(path, "pixdim[0] (qfac) is not finite");
  if (!std::isfinite(slope) || !std::isfinite(inter))
    fail(path, "scl_slope or scl_inter is not finite");
  if (qform > 0) {
    for (double q : quatern) {
      if (!std::isfinite(q)) fail(path, "the qform's quaternion or offset is not finite");
    }
    if (quatern[0] * quatern[0] + quatern[1] * quatern[1] + quatern[2] * quatern[2] > 1.0 + 1e-4) {
      fail(path, "the qform's quaternion (b, c, d) is longer than 1");
    }
  }
  if (sform > 0) {
    for (double s : srow) {
      if (!std::isfinite(s)) fail(path, "the sform is not finite");
    }
  }
  // Every voxel must be there, and nothing past them: the file's (or stream's) size is
  // exactly the header's.
  if (gzip) {
    inflate_file(file, 0, UINT64_MAX, Codec::Gzip, info.total_bytes, nullptr, "gzip data");
  } else if (file.size() < info.total_bytes) {
    fail(path, "is " + std::to_string(file.size()) + " bytes but its " + std::to_string(n) +
                   " voxels need " + std::to_string(info.total_bytes) + " (truncated?)");
  }
  return info;
}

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

// --- VTK XML ImageData --------------------------------------------------------------------

namespace {

struct Tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t end = 0;  // just past '>'
  bool closed = false;  // <.../>
};

// The next element tag from `pos` (comments, declarations and closing tags skipped), or an
// empty name at the end. Attribute values in single or double quotes, as XML allows.
Tag next_tag(const std::string& path, const std::string& s, std::size_t pos, std::size_t limit) {
  for (;;) {
    const auto lt = s.find('<', pos);
    if (lt == std::string::npos || lt >= limit) return {};
    if (s.compare(lt, 4, "<!--") == 0) {
      const auto e = s.find("-->", lt);
      if (e == std::string::npos) fail(path, "an XML comment is not closed");
      pos = e + 3;
      continue;
    }
    if (lt + 1 < s.size() && (s[lt + 1] == '?' || s[lt + 1] == '!' || s[lt + 1] == '/')) {
      const auto e = s.find('>', lt);
      if (e == std::string::npos) fail(path, "an XML tag is not closed");
      pos = e + 1;
      continue;
    }
    Tag t;
    std::size_t i = lt + 1;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_'))
      t.name += s[i++];
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size()) fail(path, "the XML tag <" + t.name + "> is not closed");
      if (s[i] == '>') {
        t.end = i + 1;
        return t;
      }
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '>') {
        t.end = i + 2;
        t.closed = true;
        return t;
      }
      std::string key;
      while (i < s.size() && s[i] != '=' && !std::isspace(static_cast<unsigned char>(s[i])) &&
             s[i] != '>')
        key += s[i++];
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || s[i] != '=') fail(path, "XML attribute " + quote(key) + " has no value");
      ++i;
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || (s[i] != '"' && s[i] != '\''))
        fail(path, "XML attribute " + quote(key) + " is not quoted");
      const char q = s[i++];
      const auto e = s.find(q, i);
      if (e == std::string::npos) fail(path, "XML attribute " + quote(key) + " is not closed");
      t.attributes[key] = s.substr(i, e - i);
      i = e + 1;
    }
  }
}

std::size_t xml_type_size(const std::string& t) {
  if (t == "Int8" || t == "UInt8" || t == "Char" || t == "UChar") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  return 0;
}

int b64(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decodes base64 characters [from, from + chars) of s, white space skipped; '=' ends it.
std::string base64(const std::string& path, const std::string& s, std::size_t from,
                   std::size_t chars) {
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (std::size_t i = from; i < std::min(s.size(), from + chars); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (std::isspace(c)) continue;
    if (c == '=') break;
    const int v = b64(c);
    if (v < 0) fail(path, "base64 data hold " + quote(std::string(1, static_cast<char>(c))));
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

struct BlockReader {
  const std::string& path;
  std::size_t word;  // 4 (UInt32) or 8 (UInt64)
  bool swap;
  std::uint64_t at(const std::string& bytes, std::size_t i) const {
    if ((i + 1) * word > bytes.size()) fail(path, "a data array's block header is cut short");
    unsigned char b[8] = {};
    std::memcpy(b, bytes.data() + i * word, word);
    if (swap) std::reverse(b, b + word);
    if (word == 4) {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    std::uint64_t v;
    std::memcpy(&v, b, 8);
    return v;
  }
};

// One binary data array: `raw` true when its bytes are there as they are (appended raw),
// false when base64 (inline binary, appended base64). Starts at `from` in s.
void check_binary_array(const std::string& path, const std::string& s, std::size_t from,
                        std::size_t limit, bool raw, bool compressed, const BlockReader& br,
                        std::uint64_t expected, const std::string& name) {
  const std::string where = "data array " + quote(name, 40);
  auto bytes_at = [&](std::size_t offset_bytes, std::size_t n) -> std::string {
    // Raw: bytes straight from s; base64: decode just enough characters.
    if (raw) {
      if (from + offset_bytes + n > limit) fail(path, where + " ends early (truncated?)");
      return s.substr(from + offset_bytes, n);
    }
    const std::string d = base64(path, s, from, ((offset_bytes + n + 2) / 3) * 4 + 64);
    if (d.size() < offset_bytes + n) fail(path, where + " ends early (truncated?)");
    return d.substr(offset_bytes, n);
  };
  if (!compressed) {
    const std::uint64_t declared = br.at(bytes_at(0, br.word), 0);
    if (declared != expected) {
      fail(path, where + " declares " + std::to_string(declared) + " bytes, its extent holds " +
                     std::to_string(expected));
    }
    if (raw) {
      if (from + br.word + declared > limit) fail(path, where + " ends early (truncated?)");
    } else {
      std::size_t chars = 0;
      for (std::size_t i = from; i < limit && b64(static_cast<unsigned char>(s[i])) >= 0; ++i)
        ++chars;
      if (chars * 3 / 4 + 2 < br.word + declared) fail(path, where + " ends early (truncated?)");
    }
    return;
  }
  // [nblocks][block size][last block size][compressed size of each block], then the blocks.
  const std::string h3 = bytes_at(0, 3 * br.word);
  const std::uint64_t blocks = br.at(h3, 0), block = br.at(h3, 1), last = br.at(h3, 2);
  if (blocks > (std::uint64_t{1} << 24) || (blocks > 0 && block == 0)) {
    fail(path, where + " has a block header of " + std::to_string(blocks) + " blocks of " +
                   std::to_string(block) + " bytes");
  }
  const std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block + (last ? last : block);
  if (total != expected || last > block) {
    fail(path, where + " declares " + std::to_string(total) +
                   " bytes in its blocks, its extent holds " + std::to_string(expected));
  }
  const std::size_t header_bytes = static_cast<std::size_t>((3 + blocks) * br.word);
  std::string header;
  std::string data;
  if (raw) {
    header = bytes_at(0, header_bytes);
  } else {
    // The header is a base64 stream of its own, the blocks another after it.
    const std::size_t header_chars = ((header_bytes + 2) / 3) * 4;
    header = base64(path, s, from, header_chars);
    if (header.size() < header_bytes) fail(path, where + "'s block header is cut short");
    std::size_t e = from + header_chars;
    while (e < limit && b64(static_cast<unsigned char>(s[e])) >= 0) ++e;
    while (e < limit && s[e] == '=') ++e;
    data = base64(path, s, from + header_chars, e - from - header_chars);
  }
  std::uint64_t offset = raw ? header_bytes : 0;
  for (std::uint64_t i = 0; i < blocks; ++i) {
    const std::uint64_t csize = br.at(header, static_cast<std::size_t>(3 + i));
    const std::uint64_t usize = i + 1 == blocks && last ? last : block;
    const std::string& src = raw ? s : data;
    const std::size_t base = raw ? from : 0;
    const std::size_t end = raw ? limit : data.size();
    if (base + offset + csize > end)
      fail(path, where + "'s compressed blocks end early (truncated?)");
    inflate_buffer(reinterpret_cast<const unsigned char*>(src.data()) + base + offset,
                   static_cast<std::size_t>(csize), Codec::Zlib, usize, nullptr, path,
                   "compressed blocks");
    offset += csize;
  }
}

std::array<long long, 6> extent_of(const std::string& path, const std::string& text,
                                   const char* what) {
  const auto w = words(text);
  if (w.size() != 6)
    fail(path, std::string(what) + " " + quote(text) + " is not six whole numbers");
  std::array<long long, 6> e{};
  for (int i = 0; i < 6; ++i) {
    e[i] = whole(path, w[i], what);
    if (std::llabs(e[i]) > (1LL << 40))
      fail(path, std::string(what) + " " + quote(text) + " is out of range");
  }
  return e;
}

}  // namespace

void check_vti(const File& file, const ReadOptions& options) {
  const std::string& path = file.path();
  check_allocation(path, file.size());
  const std::string s = file.read_all(std::numeric_limits<std::uint64_t>::max());
  // The XML part ends where appended data begin (their bytes may hold '<').
  std::size_t xml_end = s.size();
  std::size_t appended = std::string::npos;
  bool appended_raw = true;
  Tag root = next_tag(path, s, 0, s.size());
  if (root.name != "VTKFile") fail(path, "not a VTK XML file (no <VTKFile>)");
  if (root.attributes["type"] != "ImageData") {
    fail(path, "is a VTK XML " + quote(root.attributes["type"]) + " file, not ImageData");
  }
  const std::string header_type =
      root.attributes.count("header_type") ? root.attributes["header_type"] : "UInt32";
  if (header_type != "UInt32" && header_type != "UInt64")
    fail(path, "header_type " + quote(header_type) + " is not UInt32 or UInt64");
  // VTK's default byte order, when the file names none, is the machine's (vtkXMLReader).
  const std::string order =
      root.attributes.count("byte_order") ? root.attributes["byte_order"] : "LittleEndian";
  if (order != "LittleEndian" && order != "BigEndian")
    fail(path, "byte_order " + quote(order) + " is not LittleEndian or BigEndian");
  const std::string compressor = root.attributes["compressor"];
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor") {
    fail(path, "compressor " + quote(compressor) + " is not read (vtkZLibDataCompressor is)");
  }
  const BlockReader br{path, header_type == "UInt64" ? 8u : 4u, order == "BigEndian"};
  if (const auto a = s.find("<AppendedData"); a != std::string::npos) {
    const Tag t = next_tag(path, s, a, s.size());
    const std::string enc = t.attributes.count("encoding") ? t.attributes.at("encoding") : "raw";
    if (enc != "raw" && enc != "base64")
      fail(path, "AppendedData encoding " + quote(enc) + " is not raw or base64");
    appended_raw = enc == "raw";
    const auto u = s.find('_', t.end);
    if (u == std::string::npos) fail(path, "AppendedData has no '_' before its data");
    appended = u + 1;
    xml_end = a;
  }
  if (s.find('\0') < xml_end) fail(path, "the XML holds a NUL byte");
  std::array<long long, 6> whole_extent{};
  bool have_image = false;
  std::array<long long, 6> piece{};
  bool in_piece = false;
  std::uint64_t points = 0, cells = 0;
  bool point_data = true;
  int arrays = 0;
  for (std::size_t pos = root.end;;) {
    Tag t = next_tag(path, s, pos, xml_end);
    if (t.name.empty()) break;
    pos = t.end;
    if (t.name == "ImageData") {
      if (!t.attributes.count("WholeExtent")) fail(path, "no WholeExtent in the ImageData header");
      whole_extent = extent_of(path, t.attributes["WholeExtent"], "WholeExtent");
      long long d[3];
      for (int a = 0; a < 3; ++a) d[a] = whole_extent[2 * a + 1] - whole_extent[2 * a] + 1;
      checked_count(path, d, options);
      for (const char* key : {"Origin", "Spacing", "Direction"}) {
        if (!t.attributes.count(key)) continue;
        for (const auto& w : words(t.attributes[key])) real(path, w, key);
      }
      have_image = true;
    } else if (t.name == "Piece") {
      if (!have_image) fail(path, "a Piece before ImageData");
      piece = t.attributes.count("Extent") ? extent_of(path, t.attributes["Extent"], "Piece Extent")
                                           : whole_extent;
      long long d[3], c[3];
      for (int a = 0; a < 3; ++a) {
        if (piece[2 * a] < whole_extent[2 * a] || piece[2 * a + 1] > whole_extent[2 * a + 1]) {
          fail(path,
               "a Piece's Extent " + quote(t.attributes["Extent"]) + " leaves the WholeExtent");
        }
        d[a] = piece[2 * a + 1] - piece[2 * a] + 1;
        c[a] = std::max<long long>(d[a] - 1, 1);
      }
      points = checked_count(path, d, options);
      cells = checked_count(path, c, options);
      in_piece = true;
    } else if (t.name == "PointData" || t.name == "CellData") {
      point_data = t.name == "PointData";
    } else if (t.name == "DataArray") {
      if (!in_piece) fail(path, "a DataArray outside a Piece");
      ++arrays;
      const std::string name = t.attributes["Name"];
      const std::string type = t.attributes["type"];
      const std::size_t size = xml_type_size(type);
      if (size == 0)
        fail(path, "data array " + quote(name, 40) + " has type " + quote(type) + ", not read");
      const long long comps =
          t.attributes.count("NumberOfComponents")
              ? whole(path, t.attributes["NumberOfComponents"], "NumberOfComponents")
              : 1;
      if (comps < 1 || comps > 64)
        fail(path,
             "data array " + quote(name, 40) + " has " + std::to_string(comps) + " components");
      const std::uint64_t values =
          (point_data ? points : cells) * static_cast<std::uint64_t>(comps);
      const std::uint64_t expected = values * size;
      const std::string format = t.attributes["format"];
      if (format == "appended") {
        if (appended == std::string::npos)
          fail(path, "data array " + quote(name, 40) + " is appended but there is no AppendedData");
        const long long offset = whole(path, t.attributes["offset"], "offset");
        if (offset < 0 || static_cast<std::uint64_t>(offset) >= s.size() - appended) {
          fail(path, "data array " + quote(name, 40) + "'s offset " + std::to_string(offset) +
                         " is outside the appended data");
        }
        check_binary_array(path, s, appended + static_cast<std::size_t>(offset), s.size(),
                           appended_raw, !compressor.empty(), br, expected, name);
      } else if (format == "binary" || format == "ascii") {
        if (t.closed) fail(path, "data array " + quote(name, 40) + " holds no data");
        const auto close = s.find("</DataArray>", t.end);
        if (close == std::string::npos || close > xml_end)
          fail(path, "data array " + quote(name, 40) + " is not closed");
        if (format == "ascii") {
          std::uint64_t tokens = 0;
          bool in = false;
          for (std::size_t i = t.end; i < close; ++i) {
            const bool sp = std::isspace(static_cast<unsigned char>(s[i])) != 0;
            tokens += (!sp && !in) ? 1 : 0;
            in = !sp;
          }
          if (tokens != values) {
            fail(path, "data array " + quote(name, 40) + " holds " + std::to_string(tokens) +
                           " ASCII values, its extent " + std::to_string(values));
          }
        } else {
          std::size_t b = t.end;
          while (b < close && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
          check_binary_array(path, s, b, close, false, !compressor.empty(), br, expected, name);
        }
        pos = close;
      } else {
        fail(path, "data array " + quote(name, 40) + " has format " + quote(format) +
                       ", not ascii, binary or appended");
      }
    }
  }
  if (!have_image) fail(path, "no ImageData element");
  if (arrays == 0) fail(path, "holds no data array");
}

// --- MetaImage ----------------------------------------------------------------------------

namespace {

std::size_t meta_type_size(const std::string& t) {
  if (t == "MET_CHAR" || t == "MET_UCHAR") return 1;
  if (t == "MET_SHORT" || t == "MET_USHORT") return 2;
  if (t == "MET_INT" || t == "MET_UINT" || t == "MET_FLOAT") return 4;
  if (t == "MET_DOUBLE") return 8;
  return 0;
}

// A %d pattern as MetaIO expands it (sprintf), bounded: one conversion, width at most 10.
// The files a MetaImage pattern names, by MetaIO's own rules (vtkmetaio::MetaImage::ReadStream):
// "FORMAT" reads slices 1..Z, "FORMAT MIN" slices MIN..MIN+Z-1, "FORMAT MIN MAX" steps by
// (MAX - MIN) / Z in integer arithmetic, and "FORMAT MIN MAX STEP" by STEP; the count is capped
// at Z, the slices along the last axis. A step below 1 would make MetaIO divide by zero or never
// end, fewer files than slices would leave the rest of the volume uninitialised, and with more
// words MetaIO joins the name's pieces with strncat into a buffer of the first one's size.
std::vector<std::string> meta_pattern(const std::string& path, const std::vector<std::string>& w,
                                      long long slices) {
  const std::string& fmt = w[0];
  const auto pct = fmt.find('%');
  if (pct == std::string::npos || fmt.find('%', pct + 1) != std::string::npos) {
    fail(path, "ElementDataFile pattern " + quote(fmt) + " must hold exactly one %");
  }
  std::size_t j = pct + 1;
  while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) ++j;
  if (j >= fmt.size() || fmt[j] != 'd' || j - pct - 1 > 2 ||
      std::atoi(fmt.substr(pct + 1, j - pct - 1).c_str()) > 10) {
    fail(path, "ElementDataFile pattern " + quote(fmt) +
                   " may hold one conversion like %03d, at most 10 digits wide");
  }
  if (w.size() > 4) {
    fail(path, "ElementDataFile pattern " + quote(fmt) +
                   " has more than 'FORMAT MIN MAX STEP' (a name with spaces is not read)");
  }
  long long lo = 1, hi = slices, step = 1;
  if (w.size() >= 2) {
    lo = whole(path, w[1], "ElementDataFile minimum");
    hi = lo + slices - 1;
  }
  if (w.size() >= 3) {
    hi = whole(path, w[2], "ElementDataFile maximum");
    step = (hi - lo) / slices;
  }
  if (w.size() >= 4) step = whole(path, w[3], "ElementDataFile step");
  if (std::llabs(lo) > 1000000000 || std::llabs(hi) > 1000000000 || step > 1000000000) {
    fail(path, "ElementDataFile pattern numbers beyond +-10^9");
  }
  if (step < 1) {
    fail(path, "ElementDataFile pattern steps from " + std::to_string(lo) + " by " +
                   std::to_string(step) + (w.size() == 3 ? " ((MAX - MIN) / slices)" : "") +
                   "; MetaIO needs a step of 1 or more");
  }
  const long long count = hi < lo ? 0 : std::min((hi - lo) / step + 1, slices);
  if (count < slices) {
    fail(path, "ElementDataFile pattern names " + std::to_string(count) + " files for " +
                   std::to_string(slices) + " slices");
  }
  std::vector<std::string> names;
  for (long long i = 0; i < count; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ("%" + fmt.substr(pct + 1, j - pct)).c_str(),
                  static_cast<int>(lo + i * step));
    names.push_back(fmt.substr(0, pct) + buf + fmt.substr(j + 1));
  }
  return names;
}

// The files a MetaImage LIST names, by MetaIO's rules: "LIST [D]" holds files of D dimensions
// (default and out-of-range values: NDims - 1), one name per line after the header, as many as
// the slabs of the axes above D. std::getline splits at '\n' only, MetaIO strips the trailing
// blanks and unprintable bytes but not the leading ones, and a last name without its '\n' is
// never read (the loop stops at end of file): such a name does not count here either.
std::vector<std::string> meta_list(const std::string& path, const std::vector<std::string>& w,
                                   const std::string& head, std::size_t start,
                                   const long long (&d)[3]) {
  long long file_dims = 2;
  if (w.size() > 1) {
    // MetaIO takes (int)atof of it and indexes by it: a negative value, or one no int holds,
    // would index before its arrays (found by fuzz_metaimage: "LIST 2777777777777").
    const long long v = whole(path, w[1], "ElementDataFile LIST dimension");
    if (v < 0 || v > 1000000) {
      fail(path, "ElementDataFile LIST dimension " + quote(w[1]) + " is not 0..3");
    }
    // "LIST 3" (files as deep as the volume) makes MetaIO read each file's share as
    // m_SubQuantity[3], past the three it set: no voxel is read and the volume is left
    // uninitialised (found by valgrind over the fuzz corpus).
    if (v == 3) fail(path, "ElementDataFile LIST 3 is not read by MetaIO (use LOCAL or a file)");
    if (v >= 1 && v <= 2) file_dims = v;
  }
  long long files = 1;
  for (long long a = file_dims; a < 3; ++a) files *= d[a];
  std::vector<std::string> names;
  for (std::size_t p = start; p < head.size() && static_cast<long long>(names.size()) < files;) {
    const auto e = head.find('\n', p);
    if (e == std::string::npos) break;
    std::string name = head.substr(p, e - p);
    p = e + 1;
    while (name.size() > 1 && (std::isspace(static_cast<unsigned char>(name.back())) ||
                               !std::isprint(static_cast<unsigned char>(name.back())))) {
      name.pop_back();
    }
    for (const char c : name) {
      if (!std::isprint(static_cast<unsigned char>(c)))
        fail(path, "ElementDataFile LIST name " + quote(name) + " holds an unprintable byte");
    }
    // An empty line would make MetaIO index its name at -1.
    if (name.find_first_not_of(" \t") == std::string::npos)
      fail(path, "ElementDataFile LIST holds an empty line");
    names.push_back(name);
  }
  if (static_cast<long long>(names.size()) < files) {
    fail(path, "ElementDataFile LIST names " + std::to_string(names.size()) + " of the " +
                   std::to_string(files) + " files it needs (each name ends with a newline)");
  }
  return names;
}

}  // namespace

MetaInfo check_metaimage(const File& file, const ReadOptions& options) {
  const std::string& path = file.path();
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), 1 << 20)), '\0');
  head.resize(file.read_at(0, head.data(), head.size()));
  std::map<std::string, std::string> fields;  // keys lower-cased: a superset of MetaIO's matches
  std::size_t pos = 0, data_start = 0;
  std::vector<std::string> list;
  bool data_file_seen = false;
  while (pos < head.size()) {
    auto e = head.find_first_of("\r\n", pos);
    if (e == std::string::npos) e = head.size();
    const std::string line = head.substr(pos, e - pos);
    pos = e;
    if (pos < head.size() && head[pos] == '\r') ++pos;
    if (pos < head.size() && head[pos] == '\n') ++pos;
    if (line.size() > 4096) fail(path, "a header line is longer than 4096 characters");
    // MetaIO reads the header as C strings: a NUL would make it see another header than this.
    if (line.find('\0') != std::string::npos) fail(path, "a header line holds a NUL byte");
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      fail(path, "header line " + quote(line) + " is not KEY = VALUE");
    }
    std::string key = line.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(eq + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t") + 1);
    // MetaIO matches keys case-sensitively and would not see "compresseddata" (it would read
    // the compressed bytes as voxels): a known key in another case is refused, and so is a
    // key given twice (which of the two MetaIO takes is not what this check would take).
    static const char* const known[] = {"ObjectType",
                                        "NDims",
                                        "DimSize",
                                        "ElementSpacing",
                                        "ElementSize",
                                        "Offset",
                                        "Position",
                                        "Origin",
                                        "TransformMatrix",
                                        "Orientation",
                                        "Rotation",
                                        "ElementType",
                                        "ElementNumberOfChannels",
                                        "BinaryData",
                                        "CompressedData",
                                        "CompressedDataSize",
                                        "HeaderSize",
                                        "ElementDataFile"};
    for (const char* k : known) {
      if (lower(key) == lower(k) && key != k) {
        fail(path, "key " + quote(key) + " is not MetaIO's " + quote(k) +
                       " (MetaIO matches keys in their case)");
      }
    }
    if (!fields.emplace(lower(key), value).second)
      fail(path, "key " + quote(key) + " is given twice");
    if (lower(key) == "elementdatafile") {
      data_file_seen = true;
      data_start = pos;
      break;
    }
  }
  if (!data_file_seen) fail(path, "no ElementDataFile in the MetaImage header");
  auto get = [&](const char* k) { return fields.count(k) ? fields[k] : std::string(); };
  if (!get("objecttype").empty() && get("objecttype") != "Image")
    fail(path, "ObjectType " + quote(get("objecttype")) + " is not Image");
  const auto nd = whole(path, get("ndims"), "NDims");
  if (nd != 3) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
  const auto dims = words(get("dimsize"));
  if (dims.size() != 3) fail(path, "DimSize " + quote(get("dimsize")) + " is not three sizes");
  long long d[3];
  for (int a = 0; a < 3; ++a) d[a] = whole(path, dims[a], "DimSize");
  const std::uint64_t n = checked_count(path, d, options);
  // MetaIO reads NDims numbers for each of these, from the words that follow, whatever line
  // they are on: fewer would make it take the next key for a number.
  for (const char* k : {"elementspacing", "elementsize", "offset", "position", "origin"}) {
    const auto w = words(get(k));
    if (!w.empty() && w.size() != 3) fail(path, std::string(k) + " is not three numbers");
    for (const auto& x : w) real(path, x, k);
  }
  for (const char* k : {"transformmatrix", "orientation", "rotation"}) {
    const auto w = words(get(k));
    if (w.empty()) continue;
    if (w.size() != 9) fail(path, std::string(k) + " is not nine numbers");
    const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < 9; ++i) {
      if (std::abs(real(path, w[static_cast<std::size_t>(i)], k) - id[i]) > 1e-9) {
        // VTK 9.1's MetaImage reader drops the orientation: refuse rather than misplace.
        fail(path, "has an oblique " + std::string(k) +
                       ", which this build's MetaImage reader would drop");
      }
    }
  }
  const std::string type = get("elementtype");
  const std::size_t size = meta_type_size(type);
  if (size == 0) fail(path, "ElementType " + quote(type) + " is not read (MET_CHAR .. MET_DOUBLE)");
  const std::string channels = get("elementnumberofchannels");
  if (!channels.empty() && whole(path, channels, "ElementNumberOfChannels") != 1) {
    fail(path, "has " + channels + " channels a voxel; a label map or intensity image has one");
  }
  const std::string binary = lower(get("binarydata"));
  if (!binary.empty() && binary != "true" && binary != "false")
    fail(path, "BinaryData " + quote(binary) + " is not True or False");
  if (binary == "false")
    fail(path, "holds ASCII data (BinaryData = False), which this reader does not take");
  const std::string compressed_s = lower(get("compresseddata"));
  const bool compressed = compressed_s == "true";
  const long long header_size =
      get("headersize").empty() ? 0 : whole(path, get("headersize"), "HeaderSize");
  if (header_size < -1) fail(path, "HeaderSize " + std::to_string(header_size) + " is negative");
  if (header_size == -1 && compressed) fail(path, "HeaderSize -1 with compressed data");
  const std::uint64_t needed = n * size;
  check_allocation(path, needed + 4 * n);

  MetaInfo info;
  const auto w = words(get("elementdatafile"));
  if (w.empty()) fail(path, "ElementDataFile is empty");
  std::vector<std::string> names;
  // MetaIO's order: the whole value LOCAL (three spellings), then anything that begins with
  // LIST, then anything holding a %, else one file name.
  const std::string value = get("elementdatafile");
  if (value == "LOCAL" || value == "Local" || value == "local") {
    // The data follow the header in this file.
  } else if (value.compare(0, 4, "LIST") == 0) {
    names = meta_list(path, w, head, data_start, d);
  } else if (value.find('%') != std::string::npos) {
    names = meta_pattern(path, w, d[2]);
  } else {
    names.push_back(value);
  }
  for (const auto& name : names) check_relative_name(path, name, "data file");
  for (const auto& name : names) {
    if (name.size() > 200)
      fail(path, "ElementDataFile name " + quote(name) + " is longer than 200 characters");
    info.data_files.emplace_back(name, open_beside(path, name, "data file"));
  }
  if (compressed && info.data_files.size() > 1)
    fail(path, "compressed data in several files are not read");
  // MetaIO inflates CompressedDataSize bytes and, without it, fails with a message on stderr
  // and the voxels left uninitialised: the size is required here.
  const std::string cs = get("compresseddatasize");
  if (compressed && cs.empty()) fail(path, "CompressedData = True without CompressedDataSize");
  const long long csize = compressed ? whole(path, cs, "CompressedDataSize") : 0;
  if (csize < 0) fail(path, "CompressedDataSize " + cs + " is negative");
  if (info.data_files.empty()) {
    if (compressed) {
      inflate_file(file, data_start, static_cast<std::uint64_t>(csize), Codec::GzipOrZlib, needed,
                   nullptr, "compressed data");
    } else {
      const std::uint64_t have =
          file.size() -
          std::min<std::uint64_t>(
              file.size(), data_start + static_cast<std::uint64_t>(std::max(0LL, header_size)));
      if (have < needed) {
        fail(path, "holds " + std::to_string(have) + " bytes of data, its " + std::to_string(n) +
                       " voxels need " + std::to_string(needed) + " (truncated?)");
      }
    }
  } else if (compressed) {
    const File& f = info.data_files.front().second;
    inflate_file(f, 0, static_cast<std::uint64_t>(csize), Codec::GzipOrZlib, needed, nullptr,
                 "compressed data");
  } else {
    // Every file holds an equal share; HeaderSize is skipped in each.
    const std::uint64_t share = needed / info.data_files.size();
    if (share * info.data_files.size() != needed) {
      fail(path, std::to_string(info.data_files.size()) + " data files do not divide its " +
                     std::to_string(needed) + " bytes");
    }
    for (const auto& [name, f] : info.data_files) {
      const std::uint64_t skip = header_size > 0 ? static_cast<std::uint64_t>(header_size) : 0;
      const std::uint64_t have = f.size() > skip ? f.size() - skip : 0;
      if (have < share) {
        fail(f.path(), "holds " + std::to_string(have) + " bytes of data, the header " + path +
                           " needs " + std::to_string(share) + " (truncated?)");
      }
    }
  }
  return info;
}

}  // namespace bsr::io::detail
