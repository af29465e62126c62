#include "bsr_io/volume_loader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bsr/error.hpp"
#include "bsr_io/colour_table.hpp"
#include "bsr_io/dicom_reader.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/orientation.hpp"
#include "bsr_io/vtk_image_reader.hpp"
#include "internal/reader_support.hpp"

namespace bsr::io {

namespace {

using detail::ends_with;

std::string describe(const Volume& v) {
  std::ostringstream os;
  os << v.dims[0] << "x" << v.dims[1] << "x" << v.dims[2] << " at " << v.spacing.x << "/"
     << v.spacing.y << "/" << v.spacing.z << " mm, origin (" << v.origin.x << ", " << v.origin.y
     << ", " << v.origin.z << "), axes " << axis_letters(v.direction);
  return os.str();
}

}  // namespace

LoadedVolume load_volume(const std::string& path, const ReadOptions& options) {
  return guard_file(path, [&] {
    LoadedVolume v;
    if (is_folder(path)) {
      v = read_dicom_series(path, options.dicom_series, options);
    } else if (ends_with(path, ".nrrd") || ends_with(path, ".nhdr")) {
      v = read_nrrd(path, options);
    } else if (ends_with(path, ".vtk") || ends_with(path, ".vti") || ends_with(path, ".mha") ||
               ends_with(path, ".mhd") || ends_with(path, ".nii") || ends_with(path, ".nii.gz")) {
      v = read_vtk_image(path, options);
    } else {
      fail(path,
           "unknown format; .nrrd, .nhdr, .seg.nrrd, .vtk, .vti, .mha, .mhd, .nii and .nii.gz are "
           "read, and a folder as a DICOM series");
    }
    // bsr_core keeps each voxel coordinate in 16 bits (bsr/volume.hpp).
    for (int a = 0; a < 3; ++a) {
      if (v.volume.dims[a] > 65535) {
        fail(path, std::string("dimension ") + "xyz"[a] + " is " +
                       std::to_string(v.volume.dims[a]) + ", at most 65535 are supported");
      }
    }
    return v;
  });
}

Volume pair_volumes(const LoadedVolume& labels, const LoadedVolume& intensity, double tolerance) {
  if (!labels.is_label_map || labels.volume.labels.empty()) {
    throw Error(labels.path + ": is not a label map");
  }
  if (intensity.volume.intensity.empty()) throw Error(intensity.path + ": holds no intensities");
  const Volume& a = labels.volume;
  const Volume& b = intensity.volume;
  bool same = a.dims[0] == b.dims[0] && a.dims[1] == b.dims[1] && a.dims[2] == b.dims[2];
  const double scale = std::min({a.spacing.x, a.spacing.y, a.spacing.z});
  const double tol = tolerance * std::max(1.0, scale);
  for (int k = 0; k < 3 && same; ++k) {
    same =
        std::abs(a.spacing[k] - b.spacing[k]) <= tol && std::abs(a.origin[k] - b.origin[k]) <= tol;
    for (int r = 0; r < 3 && same; ++r)
      same = std::abs(a.direction[k][r] - b.direction[k][r]) <= tolerance;
  }
  if (!same) {
    throw Error("labels " + labels.path + " (" + describe(a) + ") and intensities " +
                intensity.path + " (" + describe(b) + ") are not on the same grid");
  }
  Volume out = a;
  out.intensity = b.intensity;
  out.intensity_type = b.intensity_type;
  out.validate();
  return out;
}

}  // namespace bsr::io
