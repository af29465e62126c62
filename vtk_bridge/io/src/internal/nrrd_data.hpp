#pragma once
// The data of a NRRD, read here rather than by Teem (nrrd_reader.cpp says why): raw, ascii,
// hex, gzip and bzip2, with Teem's line and byte skips and byte order, from files opened
// through the gate. Sizes are proven before the array is allocated.
#include <teem/nrrd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bsr_io/file_gate.hpp"

namespace bsr::io::detail {

// One data file (or the header's own file) and where its data begin.
struct DataFile {
  File file;
  std::uint64_t offset = 0;  // after the header (attached data); 0 for a data file
};

// The whole array: every data file's share, in order, `elements` values of Teem type `type`,
// encoded as `nio` says.
std::vector<unsigned char> read_nrrd_data(const std::string& path, const NrrdIoState* nio, int type,
                                          std::vector<DataFile>& files, std::uint64_t elements);

}  // namespace bsr::io::detail
