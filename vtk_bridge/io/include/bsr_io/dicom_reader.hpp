#pragma once
// DICOM image series through GDCM: the series a folder holds, and one of them read as an
// intensity volume in LPS (DICOM's patient coordinates are LPS already). Every file goes
// through the file gate first (a regular file inside the folder, links resolved, bounded in
// size) and is handed to GDCM as bytes, never by name; a file must carry DICOM Part 10's
// preamble and "DICM" before GDCM parses it.
#include <cstdint>
#include <string>
#include <vector>

#include "bsr_io/loaded_volume.hpp"
#include "bsr_io/nrrd_reader.hpp"

namespace bsr::io {

// One series of a folder, as its files' headers describe it.
struct DicomSeries {
  std::string uid;  // SeriesInstanceUID
  std::string description;
  std::string modality;
  std::size_t files = 0;
  int rows = 0, columns = 0;
};

// The image series of the DICOM files directly in `folder` (not its subfolders), ordered by
// description then UID. A file that is not DICOM, not a regular file, or a link out of the
// folder is skipped with a warning line in `warnings` (when given). Throws bsr::Error naming
// the folder when it cannot be read or holds no image series.
std::vector<DicomSeries> list_dicom_series(const std::string& folder,
                                           std::vector<std::string>* warnings = nullptr);

// Reads one series of `folder` (its SeriesInstanceUID; empty: the folder's only series) as
// intensities: slices ordered along their normal, each checked to share the first's size,
// spacing and orientation, the slices evenly spaced (a gap or a duplicate is refused), the
// stored values mapped by their rescale slope and intercept. Monochrome, one frame per file,
// 8, 16 or 32 bits. Throws bsr::Error with one line naming the folder or file and the fault.
LoadedVolume read_dicom_series(const std::string& folder, const std::string& series_uid,
                               const ReadOptions& options = {});

// Whether `path` names a folder (what load_volume reads as a DICOM series).
bool is_folder(const std::string& path);

}  // namespace bsr::io
