#pragma once
// DICOM Part 10 files' element structure (PS3.5 section 7), walked by this reader before
// GDCM parses a byte (vtk_bridge/io/src/dicom_reader.cpp): GDCM 3.0 aborts on asserts for cut
// element headers, VRs that contradict its dictionary and some other faults.
#include <string>

namespace bsr::io::detail {

// Walks a Part 10 file's elements; fails (bsr::Error naming `path`) on the first fault. With
// header_only, the walk ends at the pixel data, whose element header must be whole; returns
// false where the bytes end before it (a prefix too short: read more).
bool check_structure(const std::string& bytes, const std::string& path, bool header_only);

}  // namespace bsr::io::detail
