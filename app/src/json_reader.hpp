#pragma once
// Reading JSON documents (sessions, presets) with the file and the field's path in every
// error, so a bad file gets one line that says where it is wrong.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include <glm/glm.hpp>

#include "bsr/error.hpp"
#include "bsr/substance.hpp"
#include "bsr_io/file_gate.hpp"

namespace bsr::app::detail {

using nlohmann::json;

// "FILE: WHERE WHAT", built without the temporaries a chain of + makes.
inline std::string message(const std::string& path, const std::string& where,
                           const std::string& what) {
  std::string m = path;
  m += ": ";
  m += where;
  m += what;
  return m;
}

inline SurfaceCharacter character_from(const std::string& path, const std::string& s) {
  for (auto c : {SurfaceCharacter::Rough, SurfaceCharacter::Normal, SurfaceCharacter::Smooth}) {
    if (s == to_string(c)) return c;
  }
  throw Error(path + ": surface character " + io::quote(s) + " is not rough, normal or smooth");
}

// A document's version: a whole number equal to `expected` (as a 64-bit value: 4294967297 is
// not 1). The value is quoted, cut at 80 characters.
inline void check_version(const std::string& path, const json& v, int expected, const char* what) {
  const bool ok =
      (v.is_number_unsigned() && v.get<std::uint64_t>() == static_cast<std::uint64_t>(expected)) ||
      (v.is_number_integer() && v.get<std::int64_t>() == expected);
  if (!ok) {
    throw Error(path + ": " + what + " version " + io::quote(v.dump(), 80) + " is not " +
                std::to_string(expected));
  }
}

// Reading with the field's name in every error.
struct JsonReader {
  const std::string& path;

  const json& at(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) {
      throw Error(path + ": " + where + " has no " + io::quote(key));
    }
    return j.at(key);
  }
  double number(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_number()) throw Error(path + ": " + where + "." + key + " is not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw Error(path + ": " + where + "." + key + " is not finite");
    return x;
  }
  bool boolean(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_boolean()) throw Error(path + ": " + where + "." + key + " is not true or false");
    return v.get<bool>();
  }
  std::string string(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_string()) throw Error(path + ": " + where + "." + key + " is not a string");
    return v.get<std::string>();
  }
  glm::dvec3 vec3(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array() || v.size() != 3) {
      throw Error(path + ": " + where + "." + key + " is not three numbers");
    }
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        throw Error(path + ": " + where + "." + key + " is not three finite numbers");
      }
      out[i] = v[i].get<double>();
    }
    return out;
  }
  // A file name written by file_name_json: a string, or {"bytes": HEX} for one that is not
  // UTF-8.
  std::string file_name(const json& j, const char* key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (v.is_string()) return v.get<std::string>();
    if (!v.is_object()) throw Error(path + ": " + where + "." + key + " is not a string");
    const std::string bad = path + ": " + where + "." + key + " is not a file name";
    if (v.size() != 1 || !v.contains("bytes") || !v["bytes"].is_string()) {
      throw Error(bad + " (a string, or {\"bytes\": HEX})");
    }
    const std::string hex = v["bytes"].get<std::string>();
    if (hex.size() % 2 != 0) throw Error(bad + " (an odd count of hex digits)");
    const auto digit = [&](char c) {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      throw Error(bad + " (" + io::quote(hex) + " is not lower-case hex)");
    };
    std::string out;
    for (std::size_t i = 0; i < hex.size(); i += 2) {
      out += static_cast<char>(digit(hex[i]) * 16 + digit(hex[i + 1]));
    }
    return out;
  }
};

// A file name as a document keeps it. JSON strings are UTF-8, and nlohmann-json refuses to
// write bytes that are not: a label map named in Latin-1 (an old archive's "caf\xe9.nrrd")
// made every save of the session and of the recent files fail (2026-12-25). Such a name, or
// one with control characters, is kept whole as {"bytes": "<lower-case hex>"}.
inline json file_name_json(const std::string& name) {
  if (io::display_text(name) == name) return name;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (const char c : name) {
    const auto b = static_cast<unsigned char>(c);
    hex += kHex[b >> 4];
    hex += kHex[b & 15];
  }
  return json{{"bytes", hex}};
}

}  // namespace bsr::app::detail
