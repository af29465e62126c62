#pragma once
#include <string>
#include <vector>

#include "bsr/frame.hpp"

namespace bsr::vtk {

// Frames of one height placed left to right, each with its caption drawn in its top-left
// corner by VTK's text rendering (needs an X display, e.g. xvfb-run). Throws bsr::Error if
// the frames differ in height or VTK reports an error.
Frame side_by_side(const std::vector<const Frame*>& frames,
                   const std::vector<std::string>& captions);

}  // namespace bsr::vtk
