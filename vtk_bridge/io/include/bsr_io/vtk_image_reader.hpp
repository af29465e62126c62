#pragma once
#include <string>

#include "bsr_io/loaded_volume.hpp"
#include "bsr_io/nrrd_reader.hpp"

namespace bsr::io {

// Reads VTK legacy structured points (.vtk, any version VTK 9.1 reads, COLOR_SCALARS and
// the old ASPECT_RATIO keyword included), VTK XML image data (.vti) and MetaImage
// (.mha/.mhd) and NIfTI-1/-2 (.nii/.nii.gz; sform, else qform, into LPS; scl_slope applied)
// through VTK's readers. Guarded, because those readers return truncated data as
// success and abort on huge extents: the header's sizes are checked against the voxel cap and
// the file first, VTK's ErrorEvents and WarningEvents are observed, exceptions around
// Update() are caught, and the result must have as many tuples as voxels and finite geometry.
// Throws bsr::Error with one line naming the file and what is wrong.
LoadedVolume read_vtk_image(const std::string& path, const ReadOptions& options = {});

}  // namespace bsr::io
