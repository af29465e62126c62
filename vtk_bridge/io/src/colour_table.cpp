#include "bsr_io/colour_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "bsr_io/file_gate.hpp"
#include "internal/reader_support.hpp"

namespace bsr::io {

namespace {

[[noreturn]] void bad_line(const std::string& path, int line, const std::string& what) {
  fail(path, "line " + std::to_string(line) + ": " + what);
}

float channel(const std::string& path, int line, double v) {
  if (!(v >= 0.0 && v <= 255.0)) bad_line(path, line, "colour component outside 0..255");
  return static_cast<float>(v / 255.0);
}

std::uint16_t label_value(const std::string& path, int line, long long v) {
  if (v < 0 || v > 65535) bad_line(path, line, "label " + std::to_string(v) + " outside 0..65535");
  return static_cast<std::uint16_t>(v);
}

// HSV with full saturation and value 0.9, hue a golden angle per label.
glm::vec3 default_colour(std::uint16_t label) {
  const double h = std::fmod(static_cast<double>(label) * 0.6180339887498949, 1.0) * 6.0;
  const double v = 0.9, s = 0.65;
  const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  glm::dvec3 rgb;
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  return glm::vec3(rgb + m);
}

std::vector<std::uint64_t> histogram_of(const LoadedVolume& v) {
  std::vector<std::uint64_t> h(65536, 0);
  for (std::uint16_t l : v.volume.labels) ++h[l];
  return h;
}

}  // namespace

std::vector<Segment> read_colour_table(const std::string& path) {
  return guard_file(path, [&] {
    // A colour table is read a line at a time through the gate: a FIFO or /dev/zero is refused
    // at once, a line may hold 4 KiB and the table 16 MiB.
    LineReader in(path, "colour table");
    std::vector<Segment> out;
    std::string text;
    int line = 0;
    std::uint64_t bytes = 0;
    while (in.next(text)) {
      ++line;
      bytes += text.size() + 1;
      if (bytes > kMaxDocumentBytes)
        fail(path, "is longer than 16 MiB; a colour table is far smaller");
      const auto start = text.find_first_not_of(" \t\r");
      if (start == std::string::npos || text[start] == '#') continue;
      Segment s;
      std::istringstream w(text);
      long long idx = 0;
      if (!(w >> idx)) bad_line(path, line, "does not start with a label value: " + quote(text));
      s.label = s.file_label = label_value(path, line, idx);
      const auto quote = text.find('"');
      if (quote != std::string::npos) {  // ITK-SNAP: IDX R G B A VIS MSH "NAME"
        double r, g, b, a;
        int vis, msh;
        if (!(w >> r >> g >> b >> a >> vis >> msh)) {
          bad_line(path, line, "expected IDX R G B A VIS MSH \"NAME\"");
        }
        const auto end = text.find('"', quote + 1);
        if (end == std::string::npos) bad_line(path, line, "name has no closing quote");
        s.name = display_text(text.substr(quote + 1, end - quote - 1));
        s.colour = {channel(path, line, r), channel(path, line, g), channel(path, line, b)};
      } else {  // 3D Slicer: IDX NAME R G B A
        double r, g, b, a;
        if (!(w >> s.name >> r >> g >> b >> a)) bad_line(path, line, "expected IDX NAME R G B A");
        s.name = display_text(s.name);
        s.colour = {channel(path, line, r), channel(path, line, g), channel(path, line, b)};
      }
      if (s.label == 0) continue;  // the background carries no substance
      out.push_back(s);
    }
    if (out.empty()) fail(path, "names no label");
    return out;
  });
}

void apply_colour_table(LoadedVolume& volume, const std::vector<Segment>& table) {
  const auto histogram = histogram_of(volume);
  std::map<std::uint16_t, Segment> by_label;
  for (const auto& s : table) by_label[s.label] = s;
  volume.segments.clear();
  for (const auto& [label, s] : by_label) {
    if (histogram[label] == 0) continue;
    Segment named = s;
    named.voxels = histogram[label];
    volume.segments.push_back(named);
  }
  add_default_segments(volume);
}

void add_default_segments(LoadedVolume& volume) {
  const auto histogram = histogram_of(volume);
  std::vector<bool> named(65536, false);
  for (const auto& s : volume.segments) named[s.label] = true;
  for (std::uint32_t l = 1; l < 65536; ++l) {
    if (histogram[l] == 0 || named[l]) continue;
    Segment s;
    s.label = s.file_label = static_cast<std::uint16_t>(l);
    s.name = "label " + std::to_string(l);
    s.colour = default_colour(s.label);
    s.voxels = histogram[l];
    volume.segments.push_back(s);
  }
  std::sort(volume.segments.begin(), volume.segments.end(),
            [](const Segment& a, const Segment& b) { return a.label < b.label; });
}

}  // namespace bsr::io
