// NRRD through Teem, guarded: Teem 1.12 (Debian 12) crashes on a `data file` pattern with %s
// or %n, aborts on error messages over about 1 KB, reads absolute data-file paths, and
// callocs the whole array before reading. So the header is checked here first, then parsed by
// Teem with the data skipped and checked against the file sizes, and only then read.
#include "bsr_vtk/nrrd_reader.hpp"

#include <teem/nrrd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "bsr/error.hpp"
#include "internal/reader_support.hpp"

namespace bsr::vtk {

namespace {

namespace fs = std::filesystem;
using detail::ends_with;
using detail::fail;

constexpr std::size_t kMaxHeaderLine = 1000;
constexpr std::size_t kMaxHeaderLines = 10000;
constexpr std::size_t kMaxPath = 900;  // keeps every Teem message under its 1 KB limit
// Deflate cannot shrink data by more than about 1032:1; bzip2 is bounded similarly.
constexpr double kMaxCompression = 1100.0;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// A data file must lie in (or below) the header's own folder.
void check_data_name(const std::string& path, const std::string& name) {
  if (name.empty()) fail(path, "empty 'data file' name");
  if (name.front() == '/') {
    fail(path,
         "data file '" + name + "' is an absolute path; data files must be beside the header");
  }
  for (const auto& part : fs::path(name)) {
    if (part == "..") fail(path, "data file '" + name + "' leaves the header's folder ('..')");
  }
}

// `data file: FMT MIN MAX STEP [SUBDIM]` with exactly one integer conversion in FMT.
void check_data_pattern(const std::string& path, const std::string& value) {
  std::istringstream in(value);
  std::string fmt;
  long long lo = 0, hi = 0, step = 0;
  if (!(in >> fmt >> lo >> hi >> step)) {
    fail(path, "data file pattern '" + value + "' is not 'FORMAT MIN MAX STEP'");
  }
  int conversions = 0;
  for (std::size_t i = 0; i < fmt.size(); ++i) {
    if (fmt[i] != '%') continue;
    std::size_t j = i + 1;
    while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) ++j;
    if (j >= fmt.size() || fmt[j] != 'd') {
      fail(path, "data file pattern '" + fmt + "' may only hold one integer conversion like %03d");
    }
    ++conversions;
    i = j;
  }
  if (conversions != 1) fail(path, "data file pattern '" + fmt + "' must hold exactly one %d");
  if (step == 0 || (hi - lo) * step < 0) {
    fail(path, "data file pattern steps from " + std::to_string(lo) + " by " +
                   std::to_string(step) + " and never reaches " + std::to_string(hi));
  }
  check_data_name(path, fmt);
}

// This reader's own pass over the header, before Teem parses it.
void prescan(const std::string& path) {
  if (path.size() > kMaxPath) fail(path.substr(0, 80) + "...", "file name is too long");
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read: " + ec.message());
  if (size == 0) fail(path, "empty file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string line;
  bool list = false;
  for (std::size_t n = 1; n <= kMaxHeaderLines; ++n) {
    line.clear();
    char c;
    bool eof = true;
    while (in.get(c)) {
      eof = false;
      if (c == '\n') break;
      line += c;
      if (line.size() > kMaxHeaderLine) {
        fail(path, "header line " + std::to_string(n) + " is longer than " +
                       std::to_string(kMaxHeaderLine) + " characters");
      }
    }
    if (n == 1) {
      if (line.size() < 8 || line.compare(0, 7, "NRRD000") != 0 ||
          !std::isdigit(static_cast<unsigned char>(line[7]))) {
        fail(path, "not a NRRD file (it does not start with NRRD000X)");
      }
      continue;
    }
    if (eof) return;
    const std::string t = trim(line);
    if (list) {  // after 'data file: LIST' every line names a data file
      if (!t.empty()) check_data_name(path, t);
      continue;
    }
    if (t.empty()) return;  // end of the header; the data follow
    if (t[0] == '#') continue;
    const auto colon = t.find(':');
    if (colon == std::string::npos) continue;  // Teem reports malformed fields
    const std::string key = t.substr(0, colon);
    if (key != "data file" && key != "datafile") continue;
    std::string value = trim(t.substr(colon + 1));
    if (value.compare(0, 4, "LIST") == 0) {
      list = true;
    } else if (value.find('%') != std::string::npos) {
      check_data_pattern(path, value);
    } else {
      check_data_name(path, value);
    }
  }
  fail(path, "header has more than " + std::to_string(kMaxHeaderLines) + " lines");
}

struct NrrdDeleter {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct IoDeleter {
  void operator()(NrrdIoState* n) const { nrrdIoStateNix(n); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdDeleter>;
using IoPtr = std::unique_ptr<NrrdIoState, IoDeleter>;

// Teem's error as one line: its messages stack a line per calling function, outermost
// first, so the last line is the cause; its "[nrrd] function: " prefix is dropped.
std::string teem_error() {
  char* err = biffGetDone(NRRD);
  std::string msg = err ? err : "unknown Teem error";
  std::free(err);
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  const auto nl = msg.rfind('\n');
  if (nl != std::string::npos) msg = msg.substr(nl + 1);
  const auto colon = msg.find(": ");
  if (msg.compare(0, 7, "[nrrd] ") == 0 && colon != std::string::npos) msg = msg.substr(colon + 2);
  return trim(msg);
}

std::string key_value(const Nrrd* n, const std::string& key) {
  char* v = nrrdKeyValueGet(n, key.c_str());
  if (!v) return {};
  std::string s(v);
  std::free(v);
  return s;
}

bool has_key(const Nrrd* n, const std::string& key) {
  char* v = nrrdKeyValueGet(n, key.c_str());
  const bool found = v != nullptr;
  std::free(v);
  return found;
}

ScalarType scalar_type_of(int type) {
  switch (type) {
    case nrrdTypeChar:
      return ScalarType::Int8;
    case nrrdTypeUChar:
      return ScalarType::UInt8;
    case nrrdTypeShort:
      return ScalarType::Int16;
    case nrrdTypeUShort:
      return ScalarType::UInt16;
    case nrrdTypeFloat:
      return ScalarType::Float32;
    default:
      return ScalarType::None;
  }
}

// Calls f with the data as a pointer of their own type (no widened copy of the volume).
template <typename F>
void with_typed_data(const Nrrd* n, F&& f) {
  switch (n->type) {
    case nrrdTypeChar:
      f(static_cast<const signed char*>(n->data));
      break;
    case nrrdTypeUChar:
      f(static_cast<const unsigned char*>(n->data));
      break;
    case nrrdTypeShort:
      f(static_cast<const short*>(n->data));
      break;
    case nrrdTypeUShort:
      f(static_cast<const unsigned short*>(n->data));
      break;
    case nrrdTypeInt:
      f(static_cast<const int*>(n->data));
      break;
    case nrrdTypeUInt:
      f(static_cast<const unsigned int*>(n->data));
      break;
    case nrrdTypeFloat:
      f(static_cast<const float*>(n->data));
      break;
    case nrrdTypeDouble:
      f(static_cast<const double*>(n->data));
      break;
    default:
      break;
  }
}

bool finite3(const double* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// Grid: spacing, direction and origin in LPS world mm.
// `first` is the index of the first spatial axis (1 for a layered .seg.nrrd).
void read_grid(const std::string& path, const Nrrd* n, unsigned first, LoadedVolume& out) {
  Volume& v = out.volume;
  for (int a = 0; a < 3; ++a) v.dims[a] = static_cast<std::int64_t>(n->axis[first + a].size);
  if (n->spaceDim == 3) {
    for (int a = 0; a < 3; ++a) {
      const double* d = n->axis[first + a].spaceDirection;
      if (!finite3(d))
        fail(path, "space direction of axis " + std::to_string(a) + " is not finite");
      const glm::dvec3 dir(d[0], d[1], d[2]);
      const double len = glm::length(dir);
      if (!(len > 0.0)) fail(path, "space direction of axis " + std::to_string(a) + " is zero");
      v.spacing[a] = len;
      v.direction[a] = dir / len;
    }
    const double* o = n->spaceOrigin;
    v.origin = finite3(o) ? glm::dvec3(o[0], o[1], o[2]) : glm::dvec3(0.0);
    if (!finite3(o) && !(std::isnan(o[0]) && std::isnan(o[1]) && std::isnan(o[2]))) {
      fail(path, "space origin is not finite");
    }
    if (n->space == nrrdSpaceRightAnteriorSuperior) {
      // RAS -> LPS: x and y change sign.
      for (int a = 0; a < 3; ++a) {
        v.direction[a].x = -v.direction[a].x;
        v.direction[a].y = -v.direction[a].y;
      }
      v.origin.x = -v.origin.x;
      v.origin.y = -v.origin.y;
    }
    if (!(std::abs(glm::determinant(v.direction)) > 1e-6))
      fail(path, "direction matrix is singular");
  } else {
    for (int a = 0; a < 3; ++a) {
      const double s = n->axis[first + a].spacing;
      if (std::isnan(s)) {
        v.spacing[a] = 1.0;  // unspecified: unit spacing
      } else if (!std::isfinite(s) || s <= 0.0) {
        fail(path, "spacing of axis " + std::to_string(a) + " is " + std::to_string(s) +
                       ", must be positive and finite");
      } else {
        v.spacing[a] = s;
      }
    }
  }
  out.space = n->space ? airEnumStr(nrrdSpace, n->space) : "";
}

// The bytes the data can come from: the file itself, or its detached data files (listed, or
// numbered by a format already checked to hold one integer conversion).
std::uint64_t bytes_on_disk(const std::string& path, const NrrdIoState* nio) {
  std::error_code ec;
  const fs::path folder = fs::path(path).parent_path();
  std::vector<std::string> names;
  if (nio->dataFNFormat != nullptr) {
    const int step = nio->dataFNStep;
    for (int i = nio->dataFNMin; step > 0 ? i <= nio->dataFNMax : i >= nio->dataFNMax; i += step) {
      char name[1024];
      std::snprintf(name, sizeof name, nio->dataFNFormat, i);
      names.emplace_back(name);
    }
  } else if (nio->dataFNArr != nullptr) {
    for (unsigned int i = 0; i < nio->dataFNArr->len; ++i) names.emplace_back(nio->dataFN[i]);
  }
  if (names.empty()) return fs::file_size(path, ec);
  std::uint64_t total = 0;
  for (const auto& n : names) {
    const auto s = fs::file_size(fs::path(n).is_absolute() ? fs::path(n) : folder / n, ec);
    if (ec) fail(path, "data file '" + n + "' cannot be read: " + ec.message());
    total += s;
  }
  return total;
}

void read_segments(const std::string& path, const Nrrd* n, LoadedVolume& out) {
  for (int i = 0;; ++i) {
    const std::string p = "Segment" + std::to_string(i) + "_";
    if (!has_key(n, p + "LabelValue") && !has_key(n, p + "Name")) break;
    Segment s;
    s.id = key_value(n, p + "ID");
    s.name = key_value(n, p + "Name");
    const std::string label = key_value(n, p + "LabelValue");
    char* end = nullptr;
    const long value = std::strtol(label.c_str(), &end, 10);
    if (label.empty() || *end != '\0' || value < 1 || value > 65535) {
      std::ostringstream os;
      os << p << "LabelValue '" << label << "' is not a label value (1..65535)";
      fail(path, os.str());
    }
    s.label = s.file_label = static_cast<std::uint16_t>(value);
    const std::string layer = key_value(n, p + "Layer");
    if (!layer.empty()) s.layer = std::atoi(layer.c_str());
    const std::string colour = key_value(n, p + "Color");
    if (!colour.empty()) {
      std::istringstream in(colour);
      for (int c = 0; c < 3; ++c) {
        double x = std::numeric_limits<double>::quiet_NaN();
        in >> x;
        if (!(x >= 0.0 && x <= 1.0)) {
          std::ostringstream os;
          os << p << "Color '" << colour << "' must be three numbers in [0, 1]";
          fail(path, os.str());
        }
        s.colour[c] = static_cast<float>(x);
      }
    }
    if (s.name.empty()) s.name = "segment " + std::to_string(s.label);
    out.segments.push_back(s);
  }
}

// Layers to one label map: every (layer, label value) pair becomes its own substance (named
// by its segment, or "layer L value V" when the header names none), numbered in segment
// order. A voxel in several segments takes the last layer's; how many do is reported.
template <typename T>
void merge_layers(const std::string& path, const T* values, std::size_t count, unsigned layers,
                  LoadedVolume& out) {
  std::vector<std::vector<std::uint16_t>> label_of(layers, std::vector<std::uint16_t>(65536, 0));
  std::uint32_t next = 1;
  for (auto& s : out.segments) {
    if (s.layer < 0 || static_cast<unsigned>(s.layer) >= layers) {
      fail(path, "segment '" + s.name + "' is on layer " + std::to_string(s.layer) + " of " +
                     std::to_string(layers));
    }
    s.label = static_cast<std::uint16_t>(next++);
    label_of[static_cast<std::size_t>(s.layer)][s.file_label] = s.label;
  }
  std::uint64_t overlapping = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint16_t label = 0;
    int hits = 0;
    for (unsigned l = 0; l < layers; ++l) {
      // Widened through a signed type first: the values are checked to lie in 0..65535.
      const auto value = static_cast<std::uint16_t>(
          static_cast<std::int64_t>(values[l + static_cast<std::size_t>(layers) * i]));
      if (value == 0) continue;
      std::uint16_t& mapped = label_of[l][value];
      if (mapped == 0) {
        if (next > 65535) fail(path, "more than 65535 segments across its layers");
        Segment s;
        s.label = mapped = static_cast<std::uint16_t>(next++);
        s.file_label = value;
        s.layer = static_cast<int>(l);
        s.name = "layer " + std::to_string(l) + " value " + std::to_string(value);
        out.segments.push_back(s);
      }
      label = mapped;
      ++hits;
    }
    out.volume.labels[i] = label;
    overlapping += hits > 1 ? 1 : 0;
  }
  if (overlapping > 0) {
    detail::warn(out, std::to_string(overlapping) +
                          " voxels lie in segments of several layers; each is shown as its last "
                          "layer's segment");
  }
}

}  // namespace

LoadedVolume read_nrrd(const std::string& path, const ReadOptions& options) {
  prescan(path);
  nrrdStateVerboseIO = 0;  // Teem prints progress lines on stderr otherwise
  LoadedVolume out;
  out.path = path;

  // Teem parses the header with the data skipped.
  NrrdPtr header(nrrdNew());
  IoPtr nio(nrrdIoStateNew());
  nio->skipData = AIR_TRUE;
  if (nrrdLoad(header.get(), path.c_str(), nio.get())) fail(path, teem_error());
  const Nrrd* h = header.get();
  // A 3D Slicer segmentation with overlapping segments is 4D: a list axis of layers first.
  const bool seg_name = ends_with(path, ".seg.nrrd");
  const bool layered = h->dim == 4 && (seg_name || has_key(h, "Segment0_LabelValue")) &&
                       !(h->spaceDim == 3 && finite3(h->axis[0].spaceDirection));
  if (h->dim != 3 && !layered) {
    fail(path, "has " + std::to_string(h->dim) + " dimensions; a volume has 3 (4 for a layered " +
                   ".seg.nrrd, whose first axis lists the layers)");
  }
  const unsigned first = layered ? 1 : 0;
  const std::uint64_t layers = layered ? h->axis[0].size : 1;
  if (layers > 256) fail(path, std::to_string(layers) + " layers is more than 256");
  const bool integer = h->type == nrrdTypeChar || h->type == nrrdTypeUChar ||
                       h->type == nrrdTypeShort || h->type == nrrdTypeUShort ||
                       h->type == nrrdTypeInt || h->type == nrrdTypeUInt;
  if (!integer && h->type != nrrdTypeFloat && h->type != nrrdTypeDouble) {
    fail(path, std::string("type '") + airEnumStr(nrrdType, h->type) + "' is not supported");
  }
  std::uint64_t count = 1;
  for (unsigned a = first; a < first + 3; ++a) {
    if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(h->axis[a].size), &count)) {
      fail(path, "sizes overflow 64 bits");
    }
  }
  if (count > options.max_voxels) {
    fail(path, std::to_string(count) + " voxels is over the limit of " +
                   std::to_string(options.max_voxels));
  }
  read_grid(path, h, first, out);
  out.encoding = nio->encoding ? nio->encoding->name : "";
  for (char& c : out.encoding) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::uint64_t needed = count * layers * nrrdTypeSize[h->type];
  const std::uint64_t have = bytes_on_disk(path, nio.get());
  const std::string enc = out.encoding;
  const bool compressed = enc == "gzip" || enc == "bzip2";
  const double capacity =
      compressed       ? kMaxCompression * static_cast<double>(have)
      : enc == "hex"   ? 0.5 * static_cast<double>(have)
      : enc == "ascii" ? static_cast<double>(have) * static_cast<double>(nrrdTypeSize[h->type])
                       : static_cast<double>(have);
  if (static_cast<double>(needed) > capacity) {
    fail(path, "holds " + std::to_string(have) + " bytes of " + enc +
                   " data but the header needs " + std::to_string(needed) + " bytes of voxels");
  }

  // The data, now that the header and the sizes are known to be sane.
  NrrdPtr full(nrrdNew());
  if (nrrdLoad(full.get(), path.c_str(), nullptr)) fail(path, teem_error());
  const Nrrd* n = full.get();
  if (n->data == nullptr || nrrdElementNumber(n) != count * layers) {
    fail(path, "data were not read whole");
  }

  read_segments(path, n, out);
  out.is_label_map = layered || options.role == Role::Labels ||
                     (options.role == Role::Auto && (!out.segments.empty() || seg_name));
  out.format = seg_name || !out.segments.empty() ? "seg.nrrd" : "nrrd";
  out.scalar_type = scalar_type_of(n->type);

  with_typed_data(n, [&](const auto* values) {
    const std::size_t total = count * layers;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < total; ++i) {
      const auto x = static_cast<double>(values[i]);
      if (!std::isfinite(x)) fail(path, "data contain NaN or infinity");
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    out.min_value = lo;
    out.max_value = hi;
    if (!out.is_label_map) {
      out.volume.intensity.resize(count);
      for (std::size_t i = 0; i < count; ++i)
        out.volume.intensity[i] = static_cast<float>(values[i]);
      out.volume.intensity_type =
          out.scalar_type == ScalarType::None ? ScalarType::Float32 : out.scalar_type;
      return;
    }
    if (!integer) {
      fail(path,
           std::string("a label map must have integer data, not ") + airEnumStr(nrrdType, n->type));
    }
    if (lo < 0.0 || hi > 65535.0) {
      fail(path, "label values span " + std::to_string(static_cast<long long>(lo)) + ".." +
                     std::to_string(static_cast<long long>(hi)) + ", labels must be 0..65535");
    }
    out.volume.labels.resize(count);
    if (layered) {
      merge_layers(path, values, count, static_cast<unsigned>(layers), out);
    } else {
      for (std::size_t i = 0; i < count; ++i) {
        // Widened through a signed type first: lo >= 0 and hi <= 65535 were checked above.
        out.volume.labels[i] = static_cast<std::uint16_t>(static_cast<std::int64_t>(values[i]));
      }
    }
  });
  if (out.is_label_map) {
    std::vector<std::uint64_t> histogram(65536, 0);
    for (std::uint16_t l : out.volume.labels) ++histogram[l];
    for (auto& s : out.segments) {
      s.voxels = histogram[s.label];
      if (s.voxels == 0) {
        detail::warn(out, "segment '" + s.name + "' has label " + std::to_string(s.label) +
                              ", absent from the data");
      }
    }
  }
  return out;
}

}  // namespace bsr::vtk
