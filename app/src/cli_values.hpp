#pragma once
#include <array>
#include <string>

#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"

namespace bsr::app {

// Parsers for the command line's compound values. Each throws bsr::Error naming the
// option and the text it could not read.
std::array<int, 2> parse_size(const std::string& option, const std::string& text);  // WxH
std::array<double, 3> parse_view(const std::string& option,
                                 const std::string& text);  // AZ,EL[,ROLL]
std::array<std::int64_t, 3> parse_dims(const std::string& option,
                                       const std::string& text);            // NxNxN
glm::dvec3 parse_vec3(const std::string& option, const std::string& text);  // X,Y,Z
// OX,OY,OZ:P1X,P1Y,P1Z:P2X,P2Y,P2Z (vtkPlaneWidget's origin, point1, point2)
std::array<glm::dvec3, 3> parse_clip(const std::string& option, const std::string& text);
// A cut's extent by its name, "whole-plane" or "polygon"; throws naming `where` and the text.
ClipExtent parse_cut(const std::string& where, const std::string& text);

}  // namespace bsr::app
