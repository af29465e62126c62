#pragma once

namespace bsr::detail {

// Where a planar boundary sits, from the voxel centre along its normal (mm, positive outward),
// when the voxel box is a fraction f inside it: the inverse of the box's distribution along
// the normal, whose extents along it are a_in[0..2] (mm). box_offset.cpp derives it.
double box_offset(double f, const double a_in[3]);

}  // namespace bsr::detail
