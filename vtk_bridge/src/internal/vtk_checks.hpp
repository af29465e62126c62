#pragma once
// VTK pipeline errors into the project's one exception type.
#include <string>

#include "bsr/error.hpp"
#include "bsr_io/vtk_messages.hpp"

namespace bsr::vtk::detail {

// Throws the first error a pipeline reported, naming what was running.
inline void check(io::VtkErrorTrap& trap, const char* what) {
  if (!trap.caught()) return;
  const std::string line = trap.line();
  trap.clear();
  throw Error(std::string(what) + ": VTK: " + line);
}

}  // namespace bsr::vtk::detail
