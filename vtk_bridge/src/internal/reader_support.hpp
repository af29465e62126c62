#pragma once
// Helpers shared by the readers.
#include <cstdio>
#include <string>

#include "bsr/error.hpp"
#include "bsr_vtk/loaded_volume.hpp"

namespace bsr::vtk::detail {

// Every reader error is one line: the file, then what is wrong with it.
[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw Error(path + ": " + what);
}

// A problem that does not stop the load: kept with the volume (the viewer shows it) and
// printed to stderr, so a command-line user sees it too.
inline void warn(LoadedVolume& out, const std::string& what) {
  out.warnings.push_back(out.path + ": " + what);
  std::fprintf(stderr, "bsr-viewer: warning: %s\n", out.warnings.back().c_str());
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace bsr::vtk::detail
