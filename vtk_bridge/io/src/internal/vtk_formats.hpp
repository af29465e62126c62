#pragma once
// The formats read through VTK's readers, checked first by those readers' own parsing rules,
// so that VTK only ever sees a file whose data are all there and whose header it cannot
// misread: NIfTI-1/-2 headers field by field, MetaImage keys and data files (MetaIO), VTK
// legacy headers (keywords case-insensitive, as vtkDataReader lowercases them), and VTK XML
// ImageData extents and block headers. Each check fails with one line naming the file.
// One file per format: nifti_check.cpp, metaimage_check.cpp, vtk_legacy_check.cpp,
// vti_check.cpp.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bsr_io/file_gate.hpp"
#include "bsr_io/nrrd_reader.hpp"
#include "internal/reader_support.hpp"

namespace bsr::io::detail {

// What a NIfTI header says, in the file's byte order already undone.
struct NiftiInfo {
  int version = 1;           // 1 or 2
  std::int64_t dim[8] = {};  // dim[0] the dimension count
  int datatype = 0, bitpix = 0;
  std::uint64_t vox_offset = 0;
  std::uint64_t total_bytes = 0;  // vox_offset + the voxels' bytes: the (inflated) file's size
};
NiftiInfo check_nifti(const File& file, bool gzip, const ReadOptions& options);

// A legacy VTK STRUCTURED_POINTS file.
void check_vtk_legacy(const File& file, const ReadOptions& options);

// A VTK XML ImageData file (.vti): extents, every data array's bytes, block headers, and
// compressed blocks inflated once to their declared sizes.
void check_vti(const File& file, const ReadOptions& options);

// A MetaImage (.mha/.mhd) header and its data: the data files it names, opened through the
// gate beside the header, in the order MetaIO reads them, with their names as it writes them.
struct MetaInfo {
  std::vector<std::pair<std::string, File>> data_files;
};
MetaInfo check_metaimage(const File& file, const ReadOptions& options);

// Header text, shared by the checks (format_text.cpp). `whole` and `real` take the whole text
// as the number (a NUL or trailing junk fails), naming `field` in the failure; no std::stoll
// exceptions, no silent wrap-around.
long long whole(const std::string& path, const std::string& text, const char* field);
double real(const std::string& path, const std::string& text, const char* field);
std::vector<std::string> words(const std::string& s);

// The number of voxels of positive dimensions d, at most options.max_voxels.
std::uint64_t checked_count(const std::string& path, const long long d[3],
                            const ReadOptions& options);

}  // namespace bsr::io::detail
