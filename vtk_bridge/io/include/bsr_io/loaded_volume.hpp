#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/volume.hpp"

namespace bsr::io {

// A named segment of a label map (3D Slicer's Segment<N>_* keys, or a colour table entry).
struct Segment {
  std::string id;
  std::string name;
  std::uint16_t label = 0;       // the substance's label in LoadedVolume::volume
  std::uint16_t file_label = 0;  // its label value in the file (per layer, for layered files)
  glm::vec3 colour{0.8f};
  int layer = 0;
  std::uint64_t voxels = 0;  // counted in the data
};

// What a reader produced from one file: the grid (in LPS world mm: origin, spacing and the
// direction matrix, RAS files converted), its data as intensities or labels, and what the
// file said about itself.
struct LoadedVolume {
  std::string path;
  std::string format;                         // "nrrd", "seg.nrrd"
  std::string encoding;                       // raw, gzip, bzip2, ascii, hex
  std::string space;                          // as the file named it ("" when it named none)
  ScalarType scalar_type = ScalarType::None;  // of the data on disk (labels: their type)
  std::string disk_type;  // the type on disk as its library names it ("uint32", "double")
  bool is_label_map = false;
  Volume volume;  // labels filled for a label map, intensity (and empty labels) otherwise
  double min_value = 0.0, max_value = 0.0;
  std::vector<Segment> segments;      // label maps only
  std::vector<std::string> warnings;  // problems that did not stop the load, one line each
};

}  // namespace bsr::io
