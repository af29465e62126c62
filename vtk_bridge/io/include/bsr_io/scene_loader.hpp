#pragma once
#include <memory>
#include <string>
#include <vector>

#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_io/loaded_volume.hpp"
#include "bsr_io/nrrd_reader.hpp"

namespace bsr::io {

// What the user named on the command line or in a session: a label map, an intensity image,
// or both (on one grid).
struct SceneFiles {
  std::string labels;     // empty: intensity-only, substances by thresholds
  std::string intensity;  // empty: label-only
  std::string colours;    // ITK-SNAP or Slicer table naming the labels (optional)
  // Intensity-only input: ascending thresholds, each starting a substance; none: one
  // threshold by Otsu's method.
  std::vector<double> thresholds;
  ReadOptions options;
};

// A volume ready for bsr::Renderer, with one substance per segment (name, label, colour
// from the file or the table, every other Table 1 property at its default).
struct LoadedScene {
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
  std::vector<Segment> segments;      // what the files said, with voxel counts
  std::string space;                  // the label file's (or intensity file's) space
  std::vector<std::string> warnings;  // from every file read
  std::vector<double> thresholds;     // intensity-only: the ones used (Otsu's, if chosen)
};

// Throws bsr::Error naming the file and what is wrong, or the option that is.
LoadedScene load_scene(const SceneFiles& files);

// Intensity-only input made a label map: label i for the voxels at or above threshold i
// (1-based) and below the next; segments named after their intensity range.
LoadedVolume label_by_thresholds(const LoadedVolume& intensity,
                                 const std::vector<double>& thresholds);

}  // namespace bsr::io
