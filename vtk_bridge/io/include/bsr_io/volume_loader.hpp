#pragma once
#include <string>

#include "bsr_io/loaded_volume.hpp"
#include "bsr_io/nrrd_reader.hpp"

namespace bsr::io {

// Reads any supported volume file, chosen by its name: .nrrd/.nhdr/.seg.nrrd through Teem,
// .vtk/.vti/.mha/.mhd/.nii/.nii.gz through VTK, a folder as a DICOM series through GDCM
// (bsr_io/dicom_reader.hpp; options.dicom_series picks one). Throws bsr::Error naming the file.
LoadedVolume load_volume(const std::string& path, const ReadOptions& options = {});

// One bsr::Volume from a label map and an intensity image of the same grid: dims equal,
// spacing, origin and direction equal within `tolerance` (relative to the spacing, mm).
// Otherwise throws bsr::Error naming both files and both grids.
Volume pair_volumes(const LoadedVolume& labels, const LoadedVolume& intensity,
                    double tolerance = 1e-4);

}  // namespace bsr::io
