#pragma once
// Helpers shared by the readers.
#include <cctype>
#include <string>

#include "bsr_io/file_gate.hpp"
#include "bsr_io/loaded_volume.hpp"

namespace bsr::io::detail {

// A problem that does not stop the load: kept with the volume for the caller to show (the
// window's status, the command line's stderr); a library prints nothing.
inline void warn(LoadedVolume& out, const std::string& what) {
  out.warnings.push_back(out.path + ": " + what);
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ASCII lower case (header keywords and field names; never locale-dependent).
inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace bsr::io::detail
