#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace bsr::detail {

// Face bits of the six-face masks: bit 2a is the +a face, bit 2a+1 the -a face (a = x, y, z).
inline constexpr std::uint8_t face_bit(int axis, bool negative) {
  return static_cast<std::uint8_t>(1u << (2 * axis + (negative ? 1 : 0)));
}

// A voxel's grid position, in one record so that a lookup by list index (compositing's voxel
// under each pixel, at random) reads one cache line rather than one per coordinate.
struct VoxelPos {
  std::uint16_t x, y, z;
};

// A surface voxel's sub-voxel surface.
struct SurfacePlane {
  // The surface plane (normal = the stored normal, which points out of the substance) lies
  // offset_mm along it from the voxel centre, between zero (the centre is inside) and half the
  // box's extent along the normal.
  float offset_mm = 0.0f;
  // The surface's curvature there, in 1/mm, from the face neighbours' normals
  // (estimate_curvature, surface_curvature.cpp): positive where the substance is convex. The rim
  // test of a grazing voxel takes the sphere of this curvature through the plane's foot
  // instead of the flat plane where the two part by a tenth of a pixel (splat_stage.cpp).
  float curvature = 0.0f;
};

// Stage 1's output for one substance: its surface voxels V_S (26-neighbourhood rule), in
// increasing linear index, with the 16-bit encoded normal and the open-face mask (a face is
// open when the neighbour across it is not the same substance).
struct SurfaceSet {
  std::vector<VoxelPos> pos;
  std::vector<std::uint16_t> normal;
  std::vector<std::uint8_t> faces;
  // The stored normal decoded (NormalDecoder, internal/normal_decode.hpp: the floats every
  // kernel's decode gives), once in stage 1. The splat's per-voxel set-up reads it in list
  // order, and shading (stages 4 and 4b) takes G.S from it, instead of decoding the code again
  // for every view: the decode's dependent chain (int to float, the octahedral fold, a square
  // root and a division) stood before the voxel's plane, and the frog's new view took 12 %
  // longer with it (splat_stage.cpp). 12 bytes a surface voxel, beside the 9 above.
  std::vector<glm::vec3> unit_normal;
  // Across each closed face (indexed by its face bit's position, face_bit), the open faces of
  // the neighbour there, a voxel of the same substance, on the two axes off that face's; 0
  // across an open face. The splat's rim test reads it where a pixel's ray leaves the voxel
  // through a closed face: a neighbour with an open face toward the viewer is projected
  // itself, and its own footprint and plane decide that pixel (splat_stage.cpp). On the face's
  // own axis the neighbour's face toward this voxel is closed, and its other faces the way
  // the face the ray leaves by does, away from the viewer, so neither can be one toward the
  // viewer. 6 bytes a surface voxel.
  std::vector<std::array<std::uint8_t, 6>> across;
  // The surface near the voxel, one record a voxel since the splat's set-up reads both
  // (SurfacePlane). 8 bytes a surface voxel.
  std::vector<SurfacePlane> plane;

  std::size_t size() const { return pos.size(); }
  void clear() {
    pos.clear();
    normal.clear();
    faces.clear();
    unit_normal.clear();
    across.clear();
    plane.clear();
  }
};

}  // namespace bsr::detail
