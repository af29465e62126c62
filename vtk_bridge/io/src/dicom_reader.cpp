// DICOM series through GDCM's own API (Debian libgdcm-dev): headers to group and order the
// slices, then each slice's pixels. GDCM parses from memory: every file is opened and read by
// the file gate (bsr_io/file_gate.hpp) and must be a Part 10 file ("DICM" after the 128-byte
// preamble) before GDCM sees a byte, so a FIFO, a device, a link out of the folder or a file
// of some other kind never reaches it. What a header claims (rows, columns, bits, slices) is
// bounded and checked against memory before anything of that size is allocated.
#include "bsr_io/dicom_reader.hpp"

#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <streambuf>

#include <glm/glm.hpp>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "internal/dicom_structure.hpp"

namespace bsr::io {

namespace {

namespace fs = std::filesystem;
using detail::check_structure;

// Bounds: a file, the files of one folder, and a slice (rows x columns x bytes).
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;
constexpr std::size_t kMaxFiles = 100000;
constexpr std::uint64_t kMaxSliceBytes = std::uint64_t{256} << 20;
const gdcm::Tag kPixelData(0x7fe0, 0x0010);
constexpr std::uint64_t kHeaderPrefix = std::uint64_t{1} << 20;

// A read-only streambuf over bytes already in memory (GDCM reads a std::istream).
class MemoryBuf : public std::streambuf {
 public:
  explicit MemoryBuf(const std::string& bytes) {
    char* p = const_cast<char*>(bytes.data());
    setg(p, p, p + bytes.size());
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    char* target = dir == std::ios_base::beg   ? eback() + off
                   : dir == std::ios_base::cur ? gptr() + off
                                               : egptr() + off;
    if (target < eback() || target > egptr()) return pos_type(off_type(-1));
    setg(eback(), target, egptr());
    return pos_type(target - eback());
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

// What one file's header says.
struct Header {
  std::string name;  // in the folder
  std::string uid, description, modality;
  int rows = 0, columns = 0, frames = 1, bits_allocated = 0;
  // The image pixel module as the header states it (checked before GDCM decodes the image:
  // GDCM asserts on some values, e.g. more than 4 samples per pixel).
  int samples = 0, bits_stored = 0, high_bit = 0, representation = 0;
  std::string photometric;
  std::string recognition;  // (0008,0010), retired
  std::uint64_t file_bytes = 0;
  bool has_position = false, has_orientation = false, has_spacing = false;
  glm::dvec3 position{0.0};
  std::array<double, 6> orientation{};
  glm::dvec2 spacing{0.0};  // row spacing (between rows), column spacing (between columns)
};

std::string text_of(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  const gdcm::Tag t(group, element);
  if (!ds.FindDataElement(t)) return {};
  const gdcm::DataElement& de = ds.GetDataElement(t);
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (de.IsEmpty() || !bv) return {};
  std::string s(bv->GetPointer(), bv->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

// A decimal string's values ("a\b\c"): exactly n finite numbers, or false.
bool numbers_of(const std::string& s, std::size_t n, double* out) {
  std::size_t at = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t end = std::min(s.find('\\', at), s.size());
    const std::string part = s.substr(at, end - at);
    char* stop = nullptr;
    errno = 0;
    const double x = std::strtod(part.c_str(), &stop);
    if (part.empty() || stop == part.c_str() || errno != 0 || !std::isfinite(x)) return false;
    for (const char* c = stop; *c; ++c) {
      if (*c != ' ') return false;
    }
    out[k] = x;
    at = end + 1;
    if (k + 1 < n && end >= s.size()) return false;
  }
  return at > s.size();  // no more values
}

// An unsigned short (US: Rows, Columns, Bits...) from its raw bytes, little endian (the only
// byte order read: check_structure refuses the retired big-endian syntax); 0 when absent, of
// another VR or of another length. (gdcm::Attribute asserts on an element of the wrong VR.)
template <std::uint16_t Group, std::uint16_t Element>
int unsigned_short_of(const gdcm::DataSet& ds) {
  const gdcm::Tag t(Group, Element);
  if (!ds.FindDataElement(t)) return 0;
  const gdcm::DataElement& de = ds.GetDataElement(t);
  const gdcm::VR vr = de.GetVR();
  if (vr != gdcm::VR::US && vr != gdcm::VR::INVALID && vr != gdcm::VR::UN) return 0;
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (de.IsEmpty() || !bv || bv->GetLength() != 2) return 0;
  const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
  return p[0] | (p[1] << 8);
}

// The folder's entries as the gate opens them: a regular file whose real path (links
// resolved) lies in the folder, read whole (at most kMaxFileBytes), or its first `prefix`
// bytes where that is not 0 (a header is read from those first).
std::string read_entry(const fs::path& real_folder, const fs::path& entry, std::uint64_t prefix = 0,
                       std::uint64_t* size = nullptr) {
  std::error_code ec;
  const fs::path real = fs::canonical(entry, ec);
  if (ec) fail(entry.string(), "cannot be resolved: " + ec.message());
  if (real.parent_path() != real_folder) {
    fail(entry.string(), "resolves to " + quote(real.string()) + ", outside its folder");
  }
  const File f = File::open(real.string(), "DICOM");
  // The file opened is the one checked (a link swapped in between is caught here).
  char opened[4096];
  const ssize_t len = ::readlink(f.proc_path().c_str(), opened, sizeof opened - 1);
  if (len <= 0 ||
      fs::path(std::string(opened, static_cast<std::size_t>(len))).parent_path() != real_folder) {
    fail(entry.string(), "changed while it was opened");
  }
  if (size) *size = f.size();
  if (prefix > 0 && prefix < f.size()) {
    std::string head(prefix, '\0');
    head.resize(f.read_at(0, head.data(), head.size()));
    return head;
  }
  if (f.size() > kMaxFileBytes) fail(entry.string(), "is larger than 1 GiB, not a DICOM slice");
  check_allocation(entry.string(), f.size());
  return f.read_all(kMaxFileBytes);
}

bool is_part10(const std::string& bytes) {
  return bytes.size() >= 132 && bytes.compare(128, 4, "DICM") == 0;
}

// Parses a header (everything before the pixel data). False: GDCM could not.
bool parse_header(const std::string& bytes, const std::string& name, Header* h) {
  MemoryBuf buf(bytes);
  std::istream in(&buf);
  gdcm::Reader reader;
  reader.SetStream(in);
  if (!reader.ReadUpToTag(kPixelData, {kPixelData})) return false;
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  h->name = name;
  h->uid = text_of(ds, 0x0020, 0x000e);
  h->description = text_of(ds, 0x0008, 0x103e);
  h->modality = text_of(ds, 0x0008, 0x0060);
  h->rows = unsigned_short_of<0x0028, 0x0010>(ds);
  h->columns = unsigned_short_of<0x0028, 0x0011>(ds);
  h->bits_allocated = unsigned_short_of<0x0028, 0x0100>(ds);
  h->samples = unsigned_short_of<0x0028, 0x0002>(ds);
  h->bits_stored = unsigned_short_of<0x0028, 0x0101>(ds);
  h->high_bit = unsigned_short_of<0x0028, 0x0102>(ds);
  h->representation = unsigned_short_of<0x0028, 0x0103>(ds);
  h->photometric = text_of(ds, 0x0028, 0x0004);
  h->recognition = text_of(ds, 0x0008, 0x0010);
  const std::string frames = text_of(ds, 0x0028, 0x0008);
  if (!frames.empty()) h->frames = std::atoi(frames.c_str());
  double v[6];
  h->has_position = numbers_of(text_of(ds, 0x0020, 0x0032), 3, v);
  if (h->has_position) h->position = {v[0], v[1], v[2]};
  h->has_orientation = numbers_of(text_of(ds, 0x0020, 0x0037), 6, v);
  if (h->has_orientation) std::copy(v, v + 6, h->orientation.begin());
  h->has_spacing = numbers_of(text_of(ds, 0x0028, 0x0030), 2, v);
  if (h->has_spacing) h->spacing = {v[0], v[1]};
  return true;
}

// GDCM prints its warnings and errors to stderr itself; a library's faults here are this
// reader's one-line errors, so GDCM is kept quiet (process-wide, once).
void quiet_gdcm() {
  static const bool quiet = [] {
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
    return true;
  }();
  (void)quiet;
}

fs::path real_folder_of(const std::string& folder) {
  quiet_gdcm();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) fail(folder, "is not a folder");
  fs::path real = fs::canonical(folder, ec);
  if (ec) fail(folder, "cannot be resolved: " + ec.message());
  return real;
}

// Every image header of the folder; the files that are not DICOM images are named in
// `skipped`.
std::vector<Header> scan(const std::string& folder, std::vector<std::string>* skipped) {
  const fs::path real = real_folder_of(folder);
  std::vector<fs::path> entries;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (entries.size() >= kMaxFiles) fail(folder, "holds more than 100000 files");
    if (it->is_directory(ec)) continue;  // subfolders are not read
    entries.push_back(it->path());
  }
  if (ec) fail(folder, "cannot be listed: " + ec.message());
  std::sort(entries.begin(), entries.end());
  std::vector<Header> out;
  for (const fs::path& e : entries) {
    const std::string name = e.filename().string();
    std::string bytes;
    Header h;
    try {
      bytes = read_entry(real, e, kHeaderPrefix, &h.file_bytes);
    } catch (const Error& err) {
      if (skipped) skipped->push_back(err.what());  // not a regular file in the folder
      continue;
    }
    if (!is_part10(bytes)) {
      if (skipped) skipped->push_back(e.string() + ": not a DICOM file (no \"DICM\" at byte 128)");
      continue;
    }
    // A DICOM file that cannot be read is refused, not skipped: it may be a slice of the
    // series, and a series without it would show as whole. Its elements are walked before
    // GDCM parses any (GDCM asserts on some cut headers); a prefix that ends before the
    // pixel data is read whole.
    if (!check_structure(bytes, e.string(), true)) {
      if (bytes.size() < h.file_bytes) bytes = read_entry(real, e);
      check_structure(bytes, e.string(), false);  // throws, naming the fault, if it has one
    }
    if (!parse_header(bytes, name, &h)) fail(e.string(), "GDCM cannot parse its header");
    if (h.rows == 0 || h.columns == 0) {
      if (skipped) skipped->push_back(e.string() + ": holds no image (no rows and columns)");
      continue;
    }
    if (h.uid.empty()) {
      if (skipped) skipped->push_back(e.string() + ": has no SeriesInstanceUID");
      continue;
    }
    out.push_back(std::move(h));
  }
  return out;
}

// Stored values to intensities, value = stored x slope + intercept, the range kept: n values
// of one integer type from raw bytes (memcpy: the buffer need not be aligned).
template <typename T>
void widen(const char* src, std::uint64_t n, double slope, double intercept, float* dst, double* lo,
           double* hi) {
  for (std::uint64_t i = 0; i < n; ++i) {
    T x;
    std::memcpy(&x, src + i * sizeof(T), sizeof(T));
    const double value = static_cast<double>(x) * slope + intercept;
    dst[i] = static_cast<float>(value);
    *lo = std::min(*lo, value);
    *hi = std::max(*hi, value);
  }
}

struct StoredType {
  int bytes;
  void (*widen)(const char*, std::uint64_t, double, double, float*, double*, double*);
};

// The integer types read; nullopt for any other (floating point, 64-bit, packed 12-bit).
std::optional<StoredType> stored_type(gdcm::PixelFormat::ScalarType type) {
  switch (type) {
    case gdcm::PixelFormat::UINT8:
      return StoredType{1, &widen<std::uint8_t>};
    case gdcm::PixelFormat::INT8:
      return StoredType{1, &widen<std::int8_t>};
    case gdcm::PixelFormat::UINT16:
      return StoredType{2, &widen<std::uint16_t>};
    case gdcm::PixelFormat::INT16:
      return StoredType{2, &widen<std::int16_t>};
    case gdcm::PixelFormat::UINT32:
      return StoredType{4, &widen<std::uint32_t>};
    case gdcm::PixelFormat::INT32:
      return StoredType{4, &widen<std::int32_t>};
    default:
      return std::nullopt;
  }
}

std::string mm(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x << " mm";
  return os.str();
}

}  // namespace

bool is_folder(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

std::vector<DicomSeries> list_dicom_series(const std::string& folder,
                                           std::vector<std::string>* warnings) {
  std::vector<std::string> skipped;
  const std::vector<Header> headers = scan(folder, &skipped);
  std::vector<DicomSeries> out;
  for (const Header& h : headers) {
    auto it =
        std::find_if(out.begin(), out.end(), [&](const DicomSeries& s) { return s.uid == h.uid; });
    if (it == out.end()) {
      out.push_back({h.uid, h.description, h.modality, 0, h.rows, h.columns});
      it = out.end() - 1;
    }
    ++it->files;
  }
  if (warnings) {
    for (const std::string& s : skipped) warnings->push_back("skipped " + s);
  }
  if (out.empty()) {
    fail(folder, "holds no DICOM image series" +
                     (skipped.empty() ? std::string() : " (" + skipped.front() + ")"));
  }
  std::sort(out.begin(), out.end(), [](const DicomSeries& a, const DicomSeries& b) {
    return a.description != b.description ? a.description < b.description : a.uid < b.uid;
  });
  return out;
}

LoadedVolume read_dicom_series(const std::string& folder, const std::string& series_uid,
                               const ReadOptions& options) {
  std::vector<std::string> skipped;
  std::vector<Header> all = scan(folder, &skipped);
  std::vector<std::string> uids;
  for (const Header& h : all) {
    if (std::find(uids.begin(), uids.end(), h.uid) == uids.end()) uids.push_back(h.uid);
  }
  if (uids.empty()) {
    fail(folder, "holds no DICOM image series" +
                     (skipped.empty() ? std::string() : " (" + skipped.front() + ")"));
  }
  std::string uid = series_uid;
  if (uid.empty()) {
    if (uids.size() > 1) {
      fail(folder, "holds " + std::to_string(uids.size()) + " series; choose one (" +
                       quote(uids[0]) + ", " + quote(uids[1]) + (uids.size() > 2 ? ", ..." : "") +
                       ")");
    }
    uid = uids[0];
  } else if (std::find(uids.begin(), uids.end(), uid) == uids.end()) {
    fail(folder, "holds no series " + quote(uid));
  }
  std::vector<Header> slices;
  for (Header& h : all) {
    if (h.uid == uid) slices.push_back(std::move(h));
  }
  // Geometry from the headers, before any pixel is read, against the series' most common
  // slice size (so the odd file out is the one named).
  const auto size_count = [&](const Header& h) {
    return std::count_if(slices.begin(), slices.end(), [&](const Header& o) {
      return o.rows == h.rows && o.columns == h.columns;
    });
  };
  const Header first = *std::max_element(
      slices.begin(), slices.end(),
      [&](const Header& a, const Header& b) { return size_count(a) < size_count(b); });
  const auto where = [&](const Header& h) { return (fs::path(folder) / h.name).string(); };
  for (const Header& h : slices) {
    if (!h.has_position || !h.has_orientation || !h.has_spacing) {
      fail(where(h), "has no ImagePositionPatient, ImageOrientationPatient or PixelSpacing");
    }
    if (h.frames != 1) fail(where(h), "holds " + std::to_string(h.frames) + " frames; one is read");
    if (h.rows != first.rows || h.columns != first.columns) {
      fail(where(h), std::to_string(h.columns) + "x" + std::to_string(h.rows) +
                         " pixels, the series' others " + std::to_string(first.columns) + "x" +
                         std::to_string(first.rows));
    }
    for (int k = 0; k < 6; ++k) {
      if (std::abs(h.orientation[k] - first.orientation[k]) > 1e-4) {
        fail(where(h), "is oriented unlike the series' other slices");
      }
    }
    for (int k = 0; k < 2; ++k) {
      if (!(h.spacing[k] > 0.0) ||
          std::abs(h.spacing[k] - first.spacing[k]) > 1e-4 * first.spacing[k]) {
        fail(where(h), "has a pixel spacing unlike the series' other slices, or not > 0");
      }
    }
  }
  glm::dvec3 r(first.orientation[0], first.orientation[1], first.orientation[2]);
  glm::dvec3 c(first.orientation[3], first.orientation[4], first.orientation[5]);
  if (std::abs(glm::length(r) - 1.0) > 1e-3 || std::abs(glm::length(c) - 1.0) > 1e-3 ||
      std::abs(glm::dot(r, c)) > 1e-3) {
    fail(where(first), "ImageOrientationPatient is not two perpendicular unit vectors");
  }
  r = glm::normalize(r);
  c = glm::normalize(c - glm::dot(c, r) * r);
  const glm::dvec3 n = glm::cross(r, c);
  std::sort(slices.begin(), slices.end(), [&](const Header& a, const Header& b) {
    return glm::dot(a.position, n) < glm::dot(b.position, n);
  });
  if (slices.size() < 2)
    fail(folder, "series " + quote(uid) + " has one slice; a volume needs two");
  const double d0 = glm::dot(slices.front().position, n);
  const double dz =
      (glm::dot(slices.back().position, n) - d0) / static_cast<double>(slices.size() - 1);
  const double in_plane = std::min(first.spacing.x, first.spacing.y);
  for (std::size_t k = 1; k < slices.size(); ++k) {
    const double gap = glm::dot(slices[k].position - slices[k - 1].position, n);
    if (gap < 1e-3 * in_plane) {
      fail(folder, slices[k - 1].name + " and " + slices[k].name + " lie at the same position");
    }
    if (std::abs(gap - dz) > std::max(0.01 * dz, 1e-3)) {
      fail(folder, "slices are not evenly spaced: " + mm(gap) + " between " + slices[k - 1].name +
                       " and " + slices[k].name + ", " + mm(dz) + " on average");
    }
    // Each slice straight above the first: a tilted gantry's stack is sheared.
    const glm::dvec3 off = slices[k].position - slices.front().position;
    if (glm::length(off - glm::dot(off, n) * n) > 0.01 * in_plane) {
      fail(where(slices[k]),
           "is shifted in its plane from the first slice (a tilted gantry's "
           "sheared stack is not read)");
    }
  }
  LoadedVolume out;
  out.path = folder;
  out.format = "dicom";
  out.space = "LPS (DICOM patient)";
  out.is_label_map = false;
  Volume& v = out.volume;
  v.dims[0] = first.columns;
  v.dims[1] = first.rows;
  v.dims[2] = static_cast<std::int64_t>(slices.size());
  v.spacing = {first.spacing.y, first.spacing.x, dz};  // PixelSpacing: between rows, columns
  v.origin = slices.front().position;
  v.direction = glm::dmat3(r, c, n);
  const std::uint64_t per_slice = static_cast<std::uint64_t>(v.dims[0]) * v.dims[1];
  const std::uint64_t voxels = per_slice * slices.size();
  if (voxels > options.max_voxels) {
    fail(folder, "series of " + std::to_string(voxels) + " voxels, more than the " +
                     std::to_string(options.max_voxels) + " allowed");
  }
  const std::uint64_t claimed =
      per_slice * static_cast<std::uint64_t>(std::max(8, first.bits_allocated) / 8);
  if (claimed > kMaxSliceBytes) {
    fail(where(first), std::to_string(first.columns) + "x" + std::to_string(first.rows) +
                           " pixels: a slice of more than 256 MiB");
  }
  // Memory grows with the data present: the whole volume is reserved only where the files
  // hold at least its stored bytes (uncompressed); otherwise it grows slice by slice as each
  // decodes (a compressed slice is bounded by kMaxSliceBytes).
  std::uint64_t present = 0;
  for (const Header& h : slices) present += h.file_bytes;
  check_allocation(folder, present >= claimed * slices.size() ? voxels * sizeof(float)
                                                              : per_slice * sizeof(float));
  if (present >= claimed * slices.size()) v.intensity.reserve(voxels);
  const fs::path real = real_folder_of(folder);
  out.min_value = std::numeric_limits<double>::infinity();
  out.max_value = -std::numeric_limits<double>::infinity();
  bool integer_valued = true;
  for (std::size_t k = 0; k < slices.size(); ++k) {
    const std::string path = where(slices[k]);
    const std::string bytes = read_entry(real, fs::path(folder) / slices[k].name);
    if (!is_part10(bytes)) fail(path, "changed while the series was read");
    check_structure(bytes, path, false);  // every element whole, before GDCM reads it
    const Header& sh = slices[k];
    // ACR-NEMA's retired RecognitionCode: GDCM asserts on any value but its three.
    if (!sh.recognition.empty() && sh.recognition.rfind("ACR-NEMA", 0) != 0 &&
        sh.recognition.rfind("ACRNEMA", 0) != 0 && sh.recognition.rfind("MIPS 2.0", 0) != 0) {
      fail(path, "its RecognitionCode " + quote(sh.recognition) + " is not ACR-NEMA's");
    }
    if (sh.samples != 1 || (sh.photometric != "MONOCHROME1" && sh.photometric != "MONOCHROME2")) {
      fail(path, "is not a monochrome image (SamplesPerPixel " + std::to_string(sh.samples) +
                     ", PhotometricInterpretation " + quote(sh.photometric) + ")");
    }
    if ((sh.bits_allocated != 8 && sh.bits_allocated != 16 && sh.bits_allocated != 32) ||
        sh.bits_stored < 1 || sh.bits_stored > sh.bits_allocated ||
        sh.high_bit != sh.bits_stored - 1 || sh.representation > 1 ||
        // Fewer bits stored than allocated only in 16 (12 of 16): GDCM's overlay clean-up
        // asserts on any other.
        (sh.bits_stored != sh.bits_allocated && sh.bits_allocated != 16)) {
      fail(path, "its BitsAllocated " + std::to_string(sh.bits_allocated) + ", BitsStored " +
                     std::to_string(sh.bits_stored) + ", HighBit " + std::to_string(sh.high_bit) +
                     " and PixelRepresentation " + std::to_string(sh.representation) +
                     " are not an 8, 16 or 32-bit integer image");
    }
    MemoryBuf buf(bytes);
    std::istream in(&buf);
    gdcm::ImageReader reader;
    reader.SetStream(in);
    if (!reader.Read()) fail(path, "GDCM cannot read its image");
    const gdcm::Image& image = reader.GetImage();
    const gdcm::PixelFormat& pf = image.GetPixelFormat();
    const unsigned int* dims = image.GetDimensions();
    if (image.GetNumberOfDimensions() < 2 || dims[0] != static_cast<unsigned>(first.columns) ||
        dims[1] != static_cast<unsigned>(first.rows) ||
        (image.GetNumberOfDimensions() > 2 && dims[2] != 1)) {
      fail(path, "its image is not the header's one frame of " + std::to_string(first.columns) +
                     "x" + std::to_string(first.rows));
    }
    if (pf.GetSamplesPerPixel() != 1) fail(path, "is not a monochrome image");
    const std::optional<StoredType> stored = stored_type(pf.GetScalarType());
    if (!stored) {
      fail(path, std::string("pixels of type ") + pf.GetScalarTypeAsString() +
                     "; 8, 16 or 32-bit integers are read");
    }
    const std::uint64_t length = per_slice * static_cast<std::uint64_t>(stored->bytes);
    if (length > kMaxSliceBytes) fail(path, "a slice of more than 256 MiB");
    if (image.GetBufferLength() != length)
      fail(path, "its pixel data is not rows x columns x bits");
    std::vector<char> pixels(length);
    if (!image.GetBuffer(pixels.data())) fail(path, "its pixel data cannot be decoded");
    const double slope = image.GetSlope();
    const double intercept = image.GetIntercept();
    if (!std::isfinite(slope) || !std::isfinite(intercept) || slope == 0.0) {
      fail(path, "RescaleSlope or RescaleIntercept is not a finite non-zero slope");
    }
    integer_valued =
        integer_valued && slope == std::floor(slope) && intercept == std::floor(intercept);
    v.intensity.resize((k + 1) * per_slice);
    float* dst = v.intensity.data() + k * per_slice;
    stored->widen(pixels.data(), per_slice, slope, intercept, dst, &out.min_value, &out.max_value);
    if (k == 0) {
      out.disk_type = pf.GetScalarTypeAsString();
      out.encoding =
          image.GetTransferSyntax().GetString() ? image.GetTransferSyntax().GetString() : "";
      while (!out.encoding.empty() && (out.encoding.back() == '\0' || out.encoding.back() == ' ')) {
        out.encoding.pop_back();
      }
      if (image.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::MONOCHROME1) {
        out.warnings.push_back(path +
                               ": MONOCHROME1 (lower values are shown brighter by its modality)");
      }
    }
  }
  out.scalar_type = ScalarType::Float32;
  if (integer_valued && out.min_value >= -32768.0 && out.max_value <= 32767.0) {
    out.scalar_type = ScalarType::Int16;
  }
  v.intensity_type = out.scalar_type;
  for (const std::string& s : skipped) out.warnings.push_back("skipped " + s);
  return out;
}

}  // namespace bsr::io
