#pragma once
#include <cstdint>
#include <string>

#include "bsr_io/file_gate.hpp"
#include "bsr_io/loaded_volume.hpp"

namespace bsr::io {

// What the file is to be read as; Auto: a label map if the header has 3D Slicer Segment<N>_*
// keys or the name ends in .seg.nrrd, intensities otherwise.
enum class Role { Auto, Labels, Intensity };

struct ReadOptions {
  Role role = Role::Auto;
  // Voxel count above which a file is refused before anything is allocated.
  std::uint64_t max_voxels = kMaxVoxels;
  // A folder read as a DICOM series: which (its SeriesInstanceUID; empty: the only one).
  std::string dicom_series;
};

// Reads a NRRD (.nrrd, or .nhdr with detached data): the header through Teem, without its
// data file field and with the data skipped; the data files (beside the header) and the data
// by this reader, sizes proven before anything is allocated. Teem 1.12 crashes on some data
// file patterns and allocates the whole array a header declares before reading it. Throws
// bsr::Error with one line naming the file and what is wrong.
LoadedVolume read_nrrd(const std::string& path, const ReadOptions& options = {});

}  // namespace bsr::io
