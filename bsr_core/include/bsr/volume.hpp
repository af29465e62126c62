#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace bsr {

// The scalar type the intensities had on disk. They are held as float, which represents
// every u8, i8, u16 and i16 value exactly and keeps f32 as it was, so no range is lost.
enum class ScalarType : std::uint8_t { None, UInt8, Int8, UInt16, Int16, Float32 };

const char* to_string(ScalarType type);

// How intensities map onto [0, 1], the scale Table 1's center and window live on: by the
// volume's range; a constant image maps to mid-grey.
struct IntensityNormalisation {
  float min = 0.0f;
  float scale = 1.0f;
  float operator()(float intensity) const { return (intensity - min) * scale; }
};

// A segmented image: the paper's I(p) (intensities, optional) and lambda(p) (labels).
// Voxel (i, j, k) sits at world position origin + direction * (spacing * (i, j, k)), in mm;
// label and intensity arrays are x-fastest.
struct Volume {
  std::int64_t dims[3] = {0, 0, 0};
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  glm::dmat3 direction{1.0};     // columns: world directions of the i, j and k axes
  std::vector<float> intensity;  // empty for a label-only volume
  ScalarType intensity_type = ScalarType::None;
  std::vector<std::uint16_t> labels;  // 0 is background; u8 labels are widened

  std::int64_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
  bool has_intensity() const { return !intensity.empty(); }

  // Throws bsr::Error naming the first thing that is wrong.
  void validate() const;

  // Over the intensities (identity when there are none). Throws bsr::Error if one is NaN or
  // infinite. One pass over the data: callers keep the result.
  IntensityNormalisation intensity_normalisation() const;

  glm::dvec3 index_to_world(const glm::dvec3& ijk) const;
  glm::dvec3 world_to_index(const glm::dvec3& world) const;
  // World position of the grid's centre, the paper's c_O (eq. 2) placed in the world.
  glm::dvec3 center_world() const;
  // Radius of the sphere around center_world() that holds every voxel box.
  double bounding_radius_mm() const;
  // The world corners of the voxels' box, index -0.5 to n - 0.5 on each axis: corner c lies
  // at the upper end of axis a where bit a of c is set.
  std::array<glm::dvec3, 8> box_corners() const;
};

}  // namespace bsr
