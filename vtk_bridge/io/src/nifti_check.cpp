// NIfTI-1/-2 headers checked field by field before vtkNIFTIImageReader sees them.
#include "internal/vtk_formats.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "bsr_io/inflate.hpp"

namespace bsr::io::detail {

namespace {

// --- NIfTI --------------------------------------------------------------------------------

struct Bytes {
  const unsigned char* p;
  bool swap;
  template <typename T>
  T at(std::size_t offset) const {
    T v;
    unsigned char b[sizeof(T)];
    std::memcpy(b, p + offset, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

// The bytes a datatype's voxel takes, 0 for a datatype no label map or intensity has.
int nifti_bytes(int datatype) {
  switch (datatype) {
    case 2:    // uint8
    case 256:  // int8
      return 1;
    case 4:    // int16
    case 512:  // uint16
      return 2;
    case 8:    // int32
    case 768:  // uint32
    case 16:   // float32
      return 4;
    case 64:  // float64
      return 8;
    default:
      return 0;
  }
}

std::string first_bytes_inflated(const File& f, std::size_t n) {
  std::string out;
  try {
    inflate_file(
        f, 0, UINT64_MAX, Codec::Gzip, UINT64_MAX,
        [&](const unsigned char* p, std::size_t k) {
          out.append(reinterpret_cast<const char*>(p), std::min(k, n - out.size()));
          if (out.size() >= n) throw std::length_error("enough");
        },
        "gzip data");
  } catch (const std::length_error&) {
  }
  return out;
}

}  // namespace

NiftiInfo check_nifti(const File& file, bool gzip, const ReadOptions& options) {
  const std::string& path = file.path();
  std::string head;
  if (gzip) {
    head = first_bytes_inflated(file, 544);
  } else {
    head.resize(544);
    head.resize(file.read_at(0, head.data(), head.size()));
  }
  if (head.size() < 348)
    fail(path, "is too short for a NIfTI header (" + std::to_string(head.size()) + " bytes)");
  const auto* p = reinterpret_cast<const unsigned char*>(head.data());
  NiftiInfo info;
  std::int32_t hs;
  std::memcpy(&hs, p, 4);
  bool swap = false;
  if (hs != 348 && hs != 540) {
    swap = true;
    hs = static_cast<std::int32_t>(__builtin_bswap32(static_cast<std::uint32_t>(hs)));
    if (hs != 348 && hs != 540) {
      std::int32_t raw;
      std::memcpy(&raw, p, 4);
      fail(path, "sizeof_hdr is " + std::to_string(raw) + ", not 348 (NIfTI-1) or 540 (NIfTI-2)");
    }
  }
  const Bytes b{p, swap};
  double pixdim[8];
  double quatern[6] = {}, srow[12] = {};
  int qform = 0, sform = 0;
  double slope = 0, inter = 0;
  double vox_offset = 0;
  if (hs == 348) {
    if (std::memcmp(p + 344, "n+1\0", 4) != 0) {
      fail(path, std::memcmp(p + 344, "ni1\0", 4) == 0
                     ? "is the header of a .hdr/.img pair (magic ni1); a .nii holds its data (n+1)"
                     : "has no NIfTI-1 magic 'n+1'");
    }
    for (int i = 0; i < 8; ++i) info.dim[i] = b.at<std::int16_t>(40 + 2 * i);
    info.datatype = b.at<std::int16_t>(70);
    info.bitpix = b.at<std::int16_t>(72);
    for (int i = 0; i < 8; ++i) pixdim[i] = b.at<float>(76 + 4 * i);
    vox_offset = b.at<float>(108);
    slope = b.at<float>(112);
    inter = b.at<float>(116);
    qform = b.at<std::int16_t>(252);
    sform = b.at<std::int16_t>(254);
    for (int i = 0; i < 6; ++i) quatern[i] = b.at<float>(256 + 4 * i);
    for (int i = 0; i < 12; ++i) srow[i] = b.at<float>(280 + 4 * i);
  } else {
    if (head.size() < 540) fail(path, "is too short for a NIfTI-2 header");
    if (std::memcmp(p + 4, "n+2\0", 4) != 0) fail(path, "has no NIfTI-2 magic 'n+2'");
    info.version = 2;
    info.datatype = b.at<std::int16_t>(12);
    info.bitpix = b.at<std::int16_t>(14);
    for (int i = 0; i < 8; ++i) info.dim[i] = b.at<std::int64_t>(16 + 8 * i);
    for (int i = 0; i < 8; ++i) pixdim[i] = b.at<double>(104 + 8 * i);
    const std::int64_t off = b.at<std::int64_t>(168);
    vox_offset = static_cast<double>(off);
    slope = b.at<double>(176);
    inter = b.at<double>(184);
    qform = b.at<std::int32_t>(344);
    sform = b.at<std::int32_t>(348);
    for (int i = 0; i < 6; ++i) quatern[i] = b.at<double>(352 + 8 * i);
    for (int i = 0; i < 12; ++i) srow[i] = b.at<double>(400 + 8 * i);
  }
  const std::int64_t nd = info.dim[0];
  if (nd < 1 || nd > 7) fail(path, "dim[0] is " + std::to_string(nd) + ", must be 1..7");
  if (nd < 3) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
  for (int a = 1; a <= nd; ++a) {
    if (info.dim[a] <= 0) {
      fail(path, "dim[" + std::to_string(a) + "] is " + std::to_string(info.dim[a]) +
                     ", must be positive");
    }
  }
  for (int a = 4; a <= nd; ++a) {
    if (info.dim[a] != 1) {
      fail(path, "has " + std::to_string(info.dim[a]) + " samples along dimension " +
                     std::to_string(a) + "; only single 3D volumes are read");
    }
  }
  const int bytes = nifti_bytes(info.datatype);
  if (info.datatype == 128 || info.datatype == 2304) {
    fail(path, std::string("holds ") + (info.datatype == 128 ? "RGB" : "RGBA") +
                   " colours (datatype " + std::to_string(info.datatype) +
                   "); a label map or intensity image has one value a voxel");
  }
  if (bytes == 0) {
    fail(
        path,
        "datatype " + std::to_string(info.datatype) +
            " is not one a label map or intensity image has (8-32 bit integers, float32, float64)");
  }
  if (info.bitpix != 8 * bytes) {
    fail(path, "bitpix " + std::to_string(info.bitpix) + " does not match datatype " +
                   std::to_string(info.datatype) + " (" + std::to_string(8 * bytes) + " bits)");
  }
  const long long d[3] = {info.dim[1], info.dim[2], info.dim[3]};
  const std::uint64_t n = checked_count(path, d, options);
  const std::uint64_t min_offset = hs == 348 ? 352 : 544;
  if (!std::isfinite(vox_offset) || vox_offset < static_cast<double>(min_offset) ||
      vox_offset != std::floor(vox_offset) || vox_offset > 1e15) {
    fail(path, "vox_offset " + std::to_string(vox_offset) + " is not a whole number of at least " +
                   std::to_string(min_offset) + " (the header and its extension flag)");
  }
  info.vox_offset = static_cast<std::uint64_t>(vox_offset);
  info.total_bytes = info.vox_offset + n * static_cast<std::uint64_t>(bytes);
  // VTK's array and this reader's copy of it as labels or intensities.
  check_allocation(path, n * static_cast<std::uint64_t>(bytes + 4));
  for (int a = 1; a <= 3; ++a) {
    if (!(std::isfinite(pixdim[a]) && pixdim[a] != 0.0)) {
      fail(path, "pixdim[" + std::to_string(a) + "] is " + std::to_string(pixdim[a]) +
                     ", must be finite and non-zero");
    }
  }
  if (!std::isfinite(pixdim[0])) fail(path, "pixdim[0] (qfac) is not finite");
  if (!std::isfinite(slope) || !std::isfinite(inter))
    fail(path, "scl_slope or scl_inter is not finite");
  if (qform > 0) {
    for (double q : quatern) {
      if (!std::isfinite(q)) fail(path, "the qform's quaternion or offset is not finite");
    }
    if (quatern[0] * quatern[0] + quatern[1] * quatern[1] + quatern[2] * quatern[2] > 1.0 + 1e-4) {
      fail(path, "the qform's quaternion (b, c, d) is longer than 1");
    }
  }
  if (sform > 0) {
    for (double s : srow) {
      if (!std::isfinite(s)) fail(path, "the sform is not finite");
    }
  }
  // Every voxel must be there, and nothing past them: the file's (or stream's) size is
  // exactly the header's.
  if (gzip) {
    inflate_file(file, 0, UINT64_MAX, Codec::Gzip, info.total_bytes, nullptr, "gzip data");
  } else if (file.size() < info.total_bytes) {
    fail(path, "is " + std::to_string(file.size()) + " bytes but its " + std::to_string(n) +
                   " voxels need " + std::to_string(info.total_bytes) + " (truncated?)");
  }
  return info;
}

}  // namespace bsr::io::detail
