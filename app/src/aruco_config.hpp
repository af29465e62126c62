#pragma once
#include <string>

#include "bsr_tracking/aruco_source.hpp"

namespace bsr::app {

// Reads an ArUco source's JSON file (the format bsr_tracking/aruco_source.hpp describes;
// resources/tracking/aruco_example.json is one). Relative paths are taken from the file's
// folder. Throws bsr::Error naming the file and the field that is missing, mistyped or out
// of range; the intrinsics and the markers are checked when the source opens.
tracking::ArucoSourceConfig read_aruco_config(const std::string& path);

}  // namespace bsr::app
