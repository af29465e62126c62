// NRRD: the header through Teem, the data through this reader.
//
// Teem 1.12 (Debian 12) crashes on some `data file` patterns (a %0200d overflows a 19-byte
// buffer in nrrdIoStateDataFileIterNext), reads any path a header names, and callocs the
// whole array a header declares before reading a byte. So Teem never sees a data file or the
// data: this reader splits the header into lines by Teem's own rules (a line ends at \n, \r
// or \r\n; field names are matched case-insensitively), takes the `data file` field out,
// checks it, and hands Teem the rest as a string with the data skipped. The data are then
// read here from files opened through the gate (bsr_io/file_gate.hpp): raw sizes checked
// against the files before anything is allocated, compressed streams proven whole in
// constant memory (bsr_io/inflate.hpp) before they are inflated into the destination.
#include "bsr_io/nrrd_reader.hpp"

#include <teem/nrrd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/inflate.hpp"
#include "internal/nrrd_data.hpp"
#include "internal/reader_support.hpp"

namespace bsr::io {

namespace {

using detail::DataFile;
using detail::ends_with;
using detail::lower;

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;
constexpr std::size_t kMaxHeaderLine = 1000;  // keeps every Teem message under its 1 KB limit
constexpr int kMaxPatternWidth = 10;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Where the data come from, as the header's `data file` field says.
struct DataSpec {
  bool attached = true;            // no data file: the data follow the header
  std::vector<std::string> names;  // the data files, in order
  int subdim = -1;                 // the dimension each file holds (-1: not given)
};

// The header split as Teem splits it.
struct Header {
  std::string for_teem;           // every line but the data file field (and a LIST's names)
  std::uint64_t data_offset = 0;  // where attached data begin
  bool ended_by_blank = false;    // a blank line ended the header (data may follow)
  DataSpec data;
};

// A whole number of a pattern or LIST field, at most 10 digits.
long long small_integer(const std::string& path, const std::string& text, const char* what) {
  const std::size_t digits = text.size() - (text.size() && (text[0] == '-' || text[0] == '+'));
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || digits == 0 || digits > 10 || *end != '\0' || errno != 0 ||
      v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    fail(path, std::string("data file ") + what + " " + quote(text) + " is not a whole number");
  }
  return v;
}

// `FORMAT MIN MAX STEP [SUBDIM]`, FORMAT holding exactly one %d (a width of at most 10
// digits), every other % refused. The names are made here, never by Teem.
void expand_pattern(const std::string& path, const std::vector<std::string>& w, DataSpec& spec) {
  if (w.size() != 4 && w.size() != 5) {
    fail(path, "data file pattern " + quote(w.empty() ? "" : w[0]) +
                   " is not 'FORMAT MIN MAX STEP [SUBDIM]'");
  }
  const std::string& fmt = w[0];
  std::size_t at = std::string::npos;
  int width = 0;
  bool zero = false;
  std::string before, after;
  for (std::size_t i = 0; i < fmt.size(); ++i) {
    if (fmt[i] != '%') continue;
    if (at != std::string::npos)
      fail(path, "data file pattern " + quote(fmt) + " holds more than one %");
    std::size_t j = i + 1;
    zero = j < fmt.size() && fmt[j] == '0';
    while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) ++j;
    if (j >= fmt.size() || fmt[j] != 'd') {
      fail(path, "data file pattern " + quote(fmt) +
                     " may hold one integer conversion like %03d, nothing else");
    }
    if (j - i - 1 > 2 || std::atoi(fmt.substr(i + 1, j - i - 1).c_str()) > kMaxPatternWidth) {
      fail(path, "data file pattern " + quote(fmt) + " is wider than " +
                     std::to_string(kMaxPatternWidth) + " digits");
    }
    width = std::atoi(fmt.substr(i + 1, j - i - 1).c_str());
    before = fmt.substr(0, i);
    after = fmt.substr(j + 1);
    at = i;
    i = j;
  }
  if (at == std::string::npos) fail(path, "data file pattern " + quote(fmt) + " holds no %d");
  const long long lo = small_integer(path, w[1], "pattern minimum");
  const long long hi = small_integer(path, w[2], "pattern maximum");
  const long long step = small_integer(path, w[3], "pattern step");
  if (w.size() == 5) spec.subdim = static_cast<int>(small_integer(path, w[4], "dimension"));
  if (step == 0 || (hi - lo) * step < 0) {
    fail(path, "data file pattern steps from " + std::to_string(lo) + " by " +
                   std::to_string(step) + " and never reaches " + std::to_string(hi));
  }
  const long long count = (hi - lo) / step + 1;
  // Bounded again against the axes once Teem has read the sizes; this keeps the list small.
  if (count > 65536) fail(path, "data file pattern names " + std::to_string(count) + " files");
  for (long long i = 0; i < count; ++i) {
    const long long v = lo + i * step;
    std::string number = std::to_string(v < 0 ? -v : v);
    if (static_cast<int>(number.size()) < width) {
      number.insert(0, static_cast<std::size_t>(width) - number.size(), zero ? '0' : ' ');
    }
    spec.names.push_back(before + (v < 0 ? "-" : "") + number + after);
  }
}

// The header's lines by Teem's rules, the data file field taken out and parsed.
Header split_header(const File& file) {
  const std::string& path = file.path();
  std::string text(static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), kMaxHeaderBytes)),
                   '\0');
  text.resize(file.read_at(0, text.data(), text.size()));
  if (text.empty()) fail(path, "empty file");
  Header h;
  std::size_t pos = 0;
  bool list = false;
  for (std::size_t n = 1;; ++n) {
    if (pos >= text.size()) {
      if (text.size() == kMaxHeaderBytes) fail(path, "header is longer than 1 MiB");
      h.data_offset = pos;
      break;
    }
    std::size_t end = text.find_first_of("\r\n", pos);
    const bool last = end == std::string::npos;
    if (last) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end;
    if (!last) pos += (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') ? 2 : 1;
    if (line.size() > kMaxHeaderLine) {
      fail(path, "header line " + std::to_string(n) + " is longer than " +
                     std::to_string(kMaxHeaderLine) + " characters");
    }
    if (line.find('\0') != std::string::npos)
      fail(path, "header line " + std::to_string(n) + " holds a NUL byte");
    if (n == 1) {
      if (line.size() < 8 || line.compare(0, 7, "NRRD000") != 0 ||
          !std::isdigit(static_cast<unsigned char>(line[7]))) {
        fail(path, "not a NRRD file (it does not start with NRRD000X)");
      }
      h.for_teem = line + "\n";
      continue;
    }
    const std::string t = trim(line);
    if (list) {  // after 'data file: LIST' every line to the end names a data file
      if (!t.empty()) h.data.names.push_back(t);
      if (last) h.data_offset = pos;
      continue;
    }
    if (t.empty()) {  // the end of the header; attached data follow
      h.ended_by_blank = true;
      h.data_offset = pos;
      break;
    }
    const auto colon = line.find(':');
    const bool key_value =
        colon != std::string::npos && colon + 1 < line.size() && line[colon + 1] == '=';
    if (line[0] != '#' && colon != std::string::npos && !key_value) {
      std::string key = lower(trim(line.substr(0, colon)));
      key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
      key.erase(std::remove(key.begin(), key.end(), '_'), key.end());
      if (key == "datafile") {
        std::istringstream in(trim(line.substr(colon + 1)));
        std::vector<std::string> w;
        for (std::string x; in >> x;) w.push_back(x);
        h.data.attached = false;
        if (w.empty()) fail(path, "empty 'data file' field");
        if (w[0] == "LIST") {
          if (w.size() > 2) fail(path, "data file LIST takes at most a dimension");
          if (w.size() == 2)
            h.data.subdim = static_cast<int>(small_integer(path, w[1], "dimension"));
          list = true;
        } else if (w[0].find('%') != std::string::npos || w.size() > 1) {
          expand_pattern(path, w, h.data);
        } else {
          h.data.names.push_back(w[0]);
        }
        continue;  // Teem never sees it
      }
    }
    h.for_teem += line + "\n";
    if (last) h.data_offset = pos;
  }
  if (!h.data.attached && h.data.names.empty()) fail(path, "data file LIST names no file");
  return h;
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
  // Teem quotes the header's values whole; a message carries at most 200 characters of them.
  msg = trim(msg);
  if (msg.size() > 200) msg = msg.substr(0, 200) + "...";
  for (char& c : msg) c = static_cast<unsigned char>(c) < 0x20 ? '?' : c;
  return msg;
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
void with_typed_data(int type, const void* data, F&& f) {
  switch (type) {
    case nrrdTypeChar:
      f(static_cast<const signed char*>(data));
      break;
    case nrrdTypeUChar:
      f(static_cast<const unsigned char*>(data));
      break;
    case nrrdTypeShort:
      f(static_cast<const short*>(data));
      break;
    case nrrdTypeUShort:
      f(static_cast<const unsigned short*>(data));
      break;
    case nrrdTypeInt:
      f(static_cast<const int*>(data));
      break;
    case nrrdTypeUInt:
      f(static_cast<const unsigned int*>(data));
      break;
    case nrrdTypeFloat:
      f(static_cast<const float*>(data));
      break;
    case nrrdTypeDouble:
      f(static_cast<const double*>(data));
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
  // A space of 3 dimensions places the axes; so does one of 4 whose fourth (3D Slicer's and
  // Teem's "-time" spaces) no axis and not the origin moves along. Any other space cannot
  // place a volume's three axes, and its directions are not dropped for unit spacings.
  const unsigned sd = n->spaceDim;
  bool placed = sd == 3;
  if (sd == 4) {
    placed = n->spaceOrigin[3] == 0.0 || std::isnan(n->spaceOrigin[3]);
    for (int a = 0; a < 3; ++a) placed = placed && n->axis[first + a].spaceDirection[3] == 0.0;
    if (!placed) fail(path, "moves its axes along the fourth dimension of its 4-D space");
  } else if (sd != 0 && sd != 3) {
    fail(path, "places its axes in a " + std::to_string(sd) +
                   "-dimensional space; a volume's three need 3");
  }
  if (placed) {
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
    if (n->space == nrrdSpaceRightAnteriorSuperior ||
        n->space == nrrdSpaceRightAnteriorSuperiorTime) {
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

void read_segments(const std::string& path, const Nrrd* n, std::uint64_t layers,
                   LoadedVolume& out) {
  // The header's key/value pairs, looked up by hashing: Teem's nrrdKeyValueGet compares every
  // key in turn, so four lookups a segment took 14 s for the 33,000 segments a 1 MiB header
  // holds (2026-12-25).
  std::unordered_map<std::string, std::string> keys;
  const unsigned count = nrrdKeyValueSize(n);
  for (unsigned k = 0; k < count; ++k) {
    char* key = nullptr;
    char* value = nullptr;
    nrrdKeyValueIndex(n, &key, &value, k);
    if (key != nullptr && value != nullptr) keys.emplace(key, value);
    std::free(key);
    std::free(value);
  }
  const auto value_of = [&keys](const std::string& key) {
    const auto it = keys.find(key);
    return it == keys.end() ? std::string() : it->second;
  };
  std::unordered_map<std::uint32_t, std::size_t> taken;  // (layer, value) -> segment
  for (int i = 0;; ++i) {
    const std::string p = "Segment" + std::to_string(i) + "_";
    if (keys.count(p + "LabelValue") == 0 && keys.count(p + "Name") == 0) break;
    Segment s;
    s.id = display_text(value_of(p + "ID"));
    s.name = display_text(value_of(p + "Name"));
    const std::string label = value_of(p + "LabelValue");
    char* end = nullptr;
    const long value = std::strtol(label.c_str(), &end, 10);
    if (label.empty() || *end != '\0' || value < 1 || value > 65535) {
      fail(path, p + "LabelValue " + quote(label) + " is not a label value (1..65535)");
    }
    s.label = s.file_label = static_cast<std::uint16_t>(value);
    if (s.name.empty()) s.name = "segment " + std::to_string(s.label);
    // The layer a segment's value is read from: 0 in a 3-D file, one of the list axis's
    // entries in a layered one (merge_layers); a number and nothing else, as the label.
    const std::string layer = value_of(p + "Layer");
    if (!layer.empty()) {
      const long l = std::strtol(layer.c_str(), &end, 10);
      if (*end != '\0' || l < 0 || l >= static_cast<long>(layers)) {
        fail(path, "segment " + quote(s.name) + " is on layer " + quote(layer) + ", but the file " +
                       (layers == 1 ? std::string("holds one layer (a 3-D label map)")
                                    : "holds layers 0.." + std::to_string(layers - 1)));
      }
      s.layer = static_cast<int>(l);
    }
    // Two segments with one value on one layer cannot be told apart in its voxels.
    const auto [at, fresh] = taken.emplace(
        (static_cast<std::uint32_t>(s.layer) << 16) | s.file_label, out.segments.size());
    if (!fresh) {
      fail(path, "segments " + quote(out.segments[at->second].name) + " and " + quote(s.name) +
                     " both take value " + std::to_string(value) + " on layer " +
                     std::to_string(s.layer));
    }
    const std::string colour = value_of(p + "Color");
    if (!colour.empty()) {
      std::istringstream in(colour);
      for (int c = 0; c < 3; ++c) {
        double x = std::numeric_limits<double>::quiet_NaN();
        in >> x;
        if (!(x >= 0.0 && x <= 1.0)) {
          fail(path, p + "Color " + quote(colour) + " must be three numbers in [0, 1]");
        }
        s.colour[c] = static_cast<float>(x);
      }
    }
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
  return guard_file(path, [&] {
    File file = File::open(path, "NRRD");
    Header header = split_header(file);
    nrrdStateVerboseIO = 0;  // Teem prints progress lines on stderr otherwise
    LoadedVolume out;
    out.path = path;

    // Teem parses the header, without its data file field, with the data skipped.
    NrrdPtr parsed(nrrdNew());
    IoPtr nio(nrrdIoStateNew());
    nio->skipData = AIR_TRUE;
    const std::string for_teem = header.for_teem + "\n";
    if (nrrdStringRead(parsed.get(), for_teem.c_str(), nio.get())) fail(path, teem_error());
    if (nio->dataFNFormat != nullptr || (nio->dataFNArr != nullptr && nio->dataFNArr->len > 0)) {
      fail(path, "names a data file in a form this reader does not take");
    }
    const Nrrd* h = parsed.get();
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
    if (count > options.max_voxels || count * layers > options.max_voxels) {
      fail(path, std::to_string(count * layers) + " values is over the limit of " +
                     std::to_string(options.max_voxels));
    }
    read_grid(path, h, first, out);
    out.encoding = lower(nio->encoding ? nio->encoding->name : "");
    if (nrrdTypeSize[h->type] > 1 && out.encoding != "ascii" && nio->endian == airEndianUnknown) {
      fail(path,
           "gives no 'endian' for its " + std::string(airEnumStr(nrrdType, h->type)) + " data");
    }

    // The data files: each opened through the gate, beside the header.
    std::vector<DataFile> files;
    if (header.data.attached) {
      if (!header.ended_by_blank)
        fail(path, "has no data (no blank line after the header, no data file)");
      files.push_back({std::move(file), header.data_offset});
    } else {
      const auto n_files = header.data.names.size();
      // Files hold slabs of the slowest axes: subdim axes each (all but the last by default
      // when there are several), so their count is the product of the remaining sizes.
      const unsigned dim = h->dim;
      const unsigned subdim = header.data.subdim >= 0 ? static_cast<unsigned>(header.data.subdim)
                              : n_files == 1          ? dim
                                                      : dim - 1;
      if (subdim < 1 || subdim > dim) {
        fail(path,
             "data file dimension " + std::to_string(subdim) + " is not 1.." + std::to_string(dim));
      }
      std::uint64_t slabs = 1;
      for (unsigned a = subdim; a < dim; ++a) slabs *= h->axis[a].size;
      if (slabs != n_files) {
        fail(path, "names " + std::to_string(n_files) + " data files for " + std::to_string(slabs) +
                       " slabs of " + std::to_string(subdim) + " dimensions");
      }
      // Every name is checked before any file is opened: an absolute entry in a LIST is refused
      // as such, whatever comes before it.
      for (const auto& name : header.data.names) check_relative_name(path, name, "data file");
      for (const auto& name : header.data.names)
        files.push_back({open_beside(path, name, "data file"), 0});
    }
    const std::vector<unsigned char> bytes =
        detail::read_nrrd_data(path, nio.get(), h->type, files, count * layers);
    const void* data = bytes.data();

    read_segments(path, h, layers, out);
    out.is_label_map = layered || options.role == Role::Labels ||
                       (options.role == Role::Auto && (!out.segments.empty() || seg_name));
    out.format = seg_name || !out.segments.empty() ? "seg.nrrd" : "nrrd";
    out.scalar_type = scalar_type_of(h->type);
    out.disk_type = airEnumStr(nrrdType, h->type);

    with_typed_data(h->type, data, [&](const auto* values) {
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
        fail(path, std::string("a label map must have integer data, not ") +
                       airEnumStr(nrrdType, h->type));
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
  });
}

}  // namespace bsr::io
