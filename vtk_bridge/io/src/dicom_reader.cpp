// DICOM series through GDCM's own API (Debian libgdcm-dev): headers to group and order the
// slices, then each slice's pixels. GDCM parses from memory: every file is opened and read by
// the file gate (bsr_io/file_gate.hpp) and must be a Part 10 file ("DICM" after the 128-byte
// preamble) before GDCM sees a byte, so a FIFO, a device, a link out of the folder or a file
// of some other kind never reaches it. What a header claims (rows, columns, bits, slices) is
// bounded and checked against memory before anything of that size is allocated.
#include "bsr_io/dicom_reader.hpp"

#include <gdcmDataSet.h>
#include <gdcmDict.h>
#include <gdcmDicts.h>
#include <gdcmGlobal.h>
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
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <streambuf>

#include <glm/glm.hpp>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"

namespace bsr::io {

namespace {

namespace fs = std::filesystem;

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

// DICOM's element structure (PS3.5 section 7), walked before GDCM parses a byte: GDCM 3.0
// asserts (aborts the process) on some cut or malformed element headers, so every element
// header must lie whole in the file, every defined length inside its container, every
// undefined length end at its delimiter, nested at most kMaxNesting deep. The meta group is
// explicit VR little endian; the data set as its transfer syntax says (implicit or explicit
// VR, little or big endian); a deflated data set is refused (it cannot be walked unread).
class ElementWalker {
 public:
  ElementWalker(const std::string& bytes, bool explicit_vr, bool big_endian)
      : b_(bytes), explicit_(explicit_vr), big_(big_endian) {}

  // Walks the elements in [at, end); nullopt on success, else what is wrong. With
  // stop_at_pixels, stops at the top level's pixel data once its element header is whole.
  std::optional<std::string> data_set(std::size_t at, std::size_t end, int depth,
                                      bool stop_at_pixels, std::size_t* stopped = nullptr) {
    if (depth > kMaxNesting) return "sequences nested deeper than " + std::to_string(kMaxNesting);
    while (at < end) {
      Element e;
      if (auto bad = element(at, end, &e)) return bad;
      if (stop_at_pixels && depth == 0 && e.group == 0x7fe0 && e.element == 0x0010) {
        if (stopped) *stopped = at;
        return std::nullopt;
      }
      if (auto bad = value_of(e, end, depth, &at)) return bad;
    }
    return std::nullopt;
  }

  // The meta group's end and its transfer syntax UID (explicit VR little endian elements of
  // group 0002 from byte 132).
  static std::optional<std::string> meta(const std::string& bytes, std::size_t* data_start,
                                         std::string* syntax) {
    ElementWalker w(bytes, true, false);
    // It opens with its group length, (0002,0000) UL, which says where it ends.
    Element first;
    if (auto bad = w.element(132, bytes.size(), &first)) return bad;
    if (first.group != 0x0002 || first.element != 0x0000 || first.length != 4 ||
        first.value + 4 > bytes.size()) {
      return "the meta information does not open with its group length";
    }
    const std::uint64_t meta_end = first.value + 4 + std::uint64_t{w.u32(first.value)};
    if (meta_end > bytes.size()) return "the meta information runs past the file's end";
    std::size_t at = first.value + 4;
    while (at < meta_end) {
      Element e;
      if (auto bad = w.element(at, static_cast<std::size_t>(meta_end), &e)) return bad;
      if (e.group != 0x0002 || e.undefined || e.length > meta_end - e.value) {
        return "meta element " + tag_text(e) + " runs past the meta information's end";
      }
      if (e.element == 0x0010) syntax->assign(bytes, e.value, e.length);
      at = e.value + e.length;
    }
    while (!syntax->empty() && (syntax->back() == '\0' || syntax->back() == ' ')) {
      syntax->pop_back();
    }
    *data_start = at;
    return std::nullopt;
  }

 private:
  static constexpr int kMaxNesting = 16;
  struct Element {
    std::uint16_t group = 0, element = 0;
    std::size_t value = 0;
    std::uint64_t length = 0;
    bool undefined = false, sequence = false, pixels = false;
  };

  static std::string tag_text(const Element& e) {
    char t[16];
    std::snprintf(t, sizeof t, "(%04x,%04x)", e.group, e.element);
    return t;
  }
  std::uint16_t u16(std::size_t at) const {
    const auto* p = reinterpret_cast<const unsigned char*>(b_.data() + at);
    return static_cast<std::uint16_t>(big_ ? (p[0] << 8) | p[1] : p[0] | (p[1] << 8));
  }
  std::uint32_t u32(std::size_t at) const {
    const auto* p = reinterpret_cast<const unsigned char*>(b_.data() + at);
    return big_ ? (std::uint32_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3]
                : p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t{p[3]} << 24);
  }

  // One element's header at `at` (its tag, VR and length), whole inside [at, end).
  std::optional<std::string> element(std::size_t at, std::size_t end, Element* e) const {
    if (end - at < 8) return "an element's header is cut at byte " + std::to_string(at);
    e->group = u16(at);
    e->element = u16(at + 2);
    std::size_t header = 8;
    // Items and delimiters (group FFFE) have a 4-byte length in every syntax, as every
    // element has in implicit VR; explicit VR elements name their VR first.
    if (e->group != 0xfffe && explicit_) {
      const std::string vr = b_.substr(at + 4, 2);
      // PS3.5 table 6.2-1's value representations; GDCM asserts on any other.
      static const char* const kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD",
                                         "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                         "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                         "UI", "UL", "UN", "UR", "US", "UT", "UV"};
      if (std::none_of(std::begin(kVrs), std::end(kVrs), [&](const char* v) { return vr == v; })) {
        char t[16];
        std::snprintf(t, sizeof t, "(%04x,%04x)", e->group, e->element);
        return std::string("element ") + t + " has no valid value representation (" + quote(vr) +
               ")";
      }
      // GDCM's own rule (gdcm::Attribute asserts otherwise): a public element's VR must be
      // compatible with its dictionary's.
      const gdcm::Tag tag(e->group, e->element);
      if (!tag.IsPrivate()) {
        const gdcm::VR dict = gdcm::Global::GetInstance().GetDicts().GetDictEntry(tag).GetVR();
        const gdcm::VR file_vr(gdcm::VR::GetVRType(vr.c_str()));
        if (dict != gdcm::VR::INVALID && dict != gdcm::VR::UN && !dict.Compatible(file_vr)) {
          char t[16];
          std::snprintf(t, sizeof t, "(%04x,%04x)", e->group, e->element);
          return std::string("element ") + t + " is " + vr + ", the dictionary's " +
                 gdcm::VR::GetVRString(dict);
        }
      }
      static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                          "SV", "UC", "UN", "UR", "UT", "UV"};
      const bool long_form =
          std::any_of(std::begin(kLong), std::end(kLong), [&](const char* v) { return vr == v; });
      if (long_form) {
        if (end - at < 12) return "an element's header is cut at byte " + std::to_string(at);
        e->length = u32(at + 8);
        header = 12;
      } else {
        e->length = u16(at + 6);
      }
      e->sequence = vr == "SQ";
    } else {
      e->length = u32(at + 4);
    }
    e->value = at + header;
    e->undefined = e->length == 0xffffffffu;
    e->pixels = e->group == 0x7fe0 && e->element == 0x0010;
    // An undefined length in implicit VR is a sequence's (or encapsulated pixels').
    if (e->undefined && !e->pixels) e->sequence = true;
    // Implicit VR does not say which values are sequences: one that opens with an item is.
    if (!explicit_ && !e->undefined && e->length >= 8 && e->value + 4 <= end &&
        u16(e->value) == 0xfffe && u16(e->value + 2) == 0xe000) {
      e->sequence = true;
    }
    return std::nullopt;
  }

  // Items of a defined-length sequence in [at, end), each a data set of its own.
  std::optional<std::string> items(std::size_t at, std::size_t end, int depth) {
    while (at < end) {
      Element item;
      if (auto bad = element(at, end, &item)) return bad;
      if (item.group != 0xfffe || item.element != 0xe000) return "a sequence holds a non-item";
      if (item.undefined) {
        if (auto bad = item_until_delimiter(item.value, end, depth, &at)) return bad;
      } else {
        if (item.length > end - item.value) return "an item runs past its sequence";
        if (auto bad = data_set(item.value, item.value + item.length, depth, false)) {
          return bad;
        }
        at = item.value + item.length;
      }
    }
    return std::nullopt;
  }

  // An undefined-length item's data set, to its item delimiter (FFFE,E00D).
  std::optional<std::string> item_until_delimiter(std::size_t at, std::size_t end, int depth,
                                                  std::size_t* next) {
    while (at < end) {
      if (end - at >= 8 && u16(at) == 0xfffe && u16(at + 2) == 0xe00d) {
        *next = at + 8;
        return std::nullopt;
      }
      Element e;
      if (auto bad = element(at, end, &e)) return bad;
      if (auto bad = value_of(e, end, depth, &at)) return bad;
    }
    return "an item has no delimiter before the file's end";
  }

  // An element's value, whatever it holds (bytes, a sequence of a defined or an undefined
  // length, encapsulated pixels), inside [e.value, end); *next is the byte after it.
  std::optional<std::string> value_of(const Element& e, std::size_t end, int depth,
                                      std::size_t* next) {
    if (depth > kMaxNesting) return "sequences nested deeper than " + std::to_string(kMaxNesting);
    if (e.undefined) return undefined_value(e, end, depth, next);
    if (e.length > end - e.value) {
      return "element " + tag_text(e) + " claims " + std::to_string(e.length) + " bytes, " +
             std::to_string(end - e.value) + " are left";
    }
    if (e.sequence && e.length > 0) {
      if (auto bad = items(e.value, e.value + e.length, depth + 1)) return bad;
    }
    *next = e.value + e.length;
    return std::nullopt;
  }

  // An undefined-length value (a sequence, or encapsulated pixel data): items to the sequence
  // delimiter (FFFE,E0DD).
  std::optional<std::string> undefined_value(const Element& e, std::size_t end, int depth,
                                             std::size_t* next) {
    std::size_t at = e.value;
    while (at < end) {
      Element item;
      if (auto bad = element(at, end, &item)) return bad;
      if (item.group == 0xfffe && item.element == 0xe0dd) {
        *next = item.value;
        return std::nullopt;
      }
      if (item.group != 0xfffe || item.element != 0xe000) {
        return "element " + tag_text(e) + " holds a non-item";
      }
      if (item.undefined) {
        if (e.pixels) return "a pixel data fragment of undefined length";
        if (auto bad = item_until_delimiter(item.value, end, depth + 1, &at)) return bad;
      } else {
        if (item.length > end - item.value) return "an item runs past the file's end";
        if (!e.pixels) {  // fragments are bytes; a sequence's items are data sets
          if (auto bad = data_set(item.value, item.value + item.length, depth + 1, false)) {
            return bad;
          }
        }
        at = item.value + item.length;
      }
    }
    return "element " + tag_text(e) + " has no sequence delimiter before the file's end";
  }

  const std::string& b_;
  bool explicit_, big_;
};

// Walks a Part 10 file's elements (ElementWalker); fails naming the file and the fault. With
// header_only, the walk ends at the pixel data, whose element header must be whole; returns
// false where the bytes end before it (a prefix too short: read more).
bool check_structure(const std::string& bytes, const std::string& path, bool header_only) {
  std::size_t data_start = 0;
  std::string syntax;
  if (auto bad = ElementWalker::meta(bytes, &data_start, &syntax)) fail(path, *bad);
  if (syntax.empty()) fail(path, "its meta information names no transfer syntax");
  if (syntax == "1.2.840.10008.1.2.1.99") fail(path, "a deflated data set is not read");
  if (syntax == "1.2.840.10008.1.2.2") {
    fail(path, "explicit VR big endian (a syntax retired in 2004) is not read");
  }
  const bool implicit = syntax == "1.2.840.10008.1.2";
  ElementWalker walker(bytes, !implicit, false);
  std::size_t stopped = std::string::npos;
  const auto bad = walker.data_set(data_start, bytes.size(), 0, true, &stopped);
  // Header only: the pixel data's element header reached. Otherwise perhaps only the prefix
  // ended: the caller reads the whole file and walks it all.
  if (header_only) return !bad && stopped != std::string::npos;
  if (bad) fail(path, *bad);
  if (stopped == std::string::npos) fail(path, "holds no pixel data");
  // The whole file: the pixel data and anything after it walked too.
  if (auto rest = walker.data_set(stopped, bytes.size(), 0, false)) fail(path, *rest);
  return true;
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
      check_structure(bytes, e.string(), false);  // fails, naming why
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
