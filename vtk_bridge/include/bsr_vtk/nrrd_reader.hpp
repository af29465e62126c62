#pragma once
#include <cstdint>
#include <string>

#include "bsr_vtk/loaded_volume.hpp"

namespace bsr::vtk {

// What the file is to be read as; Auto: a label map if the header has 3D Slicer Segment<N>_*
// keys or the name ends in .seg.nrrd, intensities otherwise.
enum class Role { Auto, Labels, Intensity };

struct ReadOptions {
  Role role = Role::Auto;
  // Voxel count above which a file is refused before anything is allocated.
  std::uint64_t max_voxels = std::uint64_t{1} << 31;
};

// Reads a NRRD (.nrrd, or .nhdr with detached data) through Teem. The header is checked
// first, by this reader and by Teem with the data skipped, and only then is the data read:
// Teem 1.12 crashes or aborts on some malformed headers and allocates the whole array before
// reading it. Throws bsr::Error with one line naming the file and what is wrong.
LoadedVolume read_nrrd(const std::string& path, const ReadOptions& options = {});

}  // namespace bsr::vtk
