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
};

}  // namespace bsr::app::detail
