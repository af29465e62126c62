#pragma once
// Helpers shared by the readers.
#include <string>

#include "bsr/error.hpp"

namespace bsr::vtk::detail {

// Every reader error is one line: the file, then what is wrong with it.
[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw Error(path + ": " + what);
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace bsr::vtk::detail
