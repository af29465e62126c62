#include "cli_values.hpp"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <vector>

#include "bsr/error.hpp"

namespace bsr::app {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

[[noreturn]] void bad(const std::string& option, const std::string& text, const char* expected) {
  throw Error(option + ": cannot read '" + text + "', expected " + expected);
}

double number(const std::string& option, const std::string& whole, const std::string& part,
              const char* expected) {
  if (part.empty()) bad(option, whole, expected);
  char* end = nullptr;
  const double v = std::strtod(part.c_str(), &end);
  if (end != part.c_str() + part.size() || !std::isfinite(v)) bad(option, whole, expected);
  return v;
}

long long integer(const std::string& option, const std::string& whole, const std::string& part,
                  const char* expected) {
  if (part.empty()) bad(option, whole, expected);
  char* end = nullptr;
  const long long v = std::strtoll(part.c_str(), &end, 10);
  if (end != part.c_str() + part.size()) bad(option, whole, expected);
  return v;
}

}  // namespace

std::array<int, 2> parse_size(const std::string& option, const std::string& text) {
  const char* expected = "WIDTHxHEIGHT, e.g. 512x512";
  const auto p = split(text, 'x');
  if (p.size() != 2) bad(option, text, expected);
  const long long w = integer(option, text, p[0], expected);
  const long long h = integer(option, text, p[1], expected);
  if (w < 1 || h < 1 || w > 16384 || h > 16384) {
    throw Error(option + ": size " + text + " is outside 1x1..16384x16384");
  }
  return {static_cast<int>(w), static_cast<int>(h)};
}

std::array<double, 3> parse_view(const std::string& option, const std::string& text) {
  const char* expected = "AZIMUTH,ELEVATION[,ROLL] in degrees, e.g. 30,20";
  const auto p = split(text, ',');
  if (p.size() != 2 && p.size() != 3) bad(option, text, expected);
  return {number(option, text, p[0], expected), number(option, text, p[1], expected),
          p.size() == 3 ? number(option, text, p[2], expected) : 0.0};
}

std::array<std::int64_t, 3> parse_dims(const std::string& option, const std::string& text) {
  const char* expected = "NXxNYxNZ, e.g. 180x220x200";
  const auto p = split(text, 'x');
  if (p.size() != 3) bad(option, text, expected);
  std::array<std::int64_t, 3> d{};
  for (int a = 0; a < 3; ++a) {
    d[a] = integer(option, text, p[a], expected);
    if (d[a] < 1 || d[a] > 65535)
      throw Error(option + ": dimension " + p[a] + " is outside 1..65535");
  }
  return d;
}

glm::dvec3 parse_vec3(const std::string& option, const std::string& text) {
  const char* expected = "X,Y,Z";
  const auto p = split(text, ',');
  if (p.size() != 3) bad(option, text, expected);
  return {number(option, text, p[0], expected), number(option, text, p[1], expected),
          number(option, text, p[2], expected)};
}

ClipExtent parse_cut(const std::string& where, const std::string& text) {
  const std::optional<ClipExtent> extent = parse_clip_extent(text);
  if (!extent) throw Error(where + " '" + text + "' is not whole-plane or polygon");
  return *extent;
}

std::array<glm::dvec3, 3> parse_clip(const std::string& option, const std::string& text) {
  const auto p = split(text, ':');
  if (p.size() != 3) bad(option, text, "OX,OY,OZ:P1X,P1Y,P1Z:P2X,P2Y,P2Z");
  return {parse_vec3(option, p[0]), parse_vec3(option, p[1]), parse_vec3(option, p[2])};
}

}  // namespace bsr::app
