#pragma once
// Test DICOM series, written by GDCM's own writer (gdcm::ImageWriter) from an intensity grid:
// one CT Image Storage file per slice, 16-bit signed stored values under a rescale slope and
// intercept, ImagePositionPatient, ImageOrientationPatient and PixelSpacing from the grid
// (LPS, as DICOM's patient coordinates are).
#include <string>
#include <vector>

#include "bsr/volume.hpp"

namespace bsr::test {

struct DicomSeriesSpec {
  std::string series_uid;
  std::string description = "test series";
  double slope = 1.0, intercept = 0.0;  // value = stored * slope + intercept
  bool implicit_vr = false;             // implicit VR little endian, not explicit
  // The files' names by slice (slice k is written to names[k]); empty: "slice_K.dcm".
  std::vector<std::string> names;
};

// Writes volume.intensity (values must be stored * slope + intercept for int16 stored values)
// into `folder`, one file per k slice. Throws std::runtime_error when GDCM cannot write.
void write_dicom_series(const Volume& volume, const std::string& folder,
                        const DicomSeriesSpec& spec);

}  // namespace bsr::test
