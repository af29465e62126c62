#include "internal/dicom_structure.hpp"

#include <gdcmDict.h>
#include <gdcmDicts.h>
#include <gdcmGlobal.h>
#include <gdcmTag.h>
#include <gdcmVR.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <optional>
#include <string>

#include "bsr_io/file_gate.hpp"

namespace bsr::io::detail {

namespace {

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
        return "element " + tag_text(*e) + " has no valid value representation (" + quote(vr) + ")";
      }
      // GDCM's own rule (gdcm::Attribute asserts otherwise): a public element's VR must be
      // compatible with its dictionary's.
      const gdcm::Tag tag(e->group, e->element);
      if (!tag.IsPrivate()) {
        const gdcm::VR dict = gdcm::Global::GetInstance().GetDicts().GetDictEntry(tag).GetVR();
        const gdcm::VR file_vr(gdcm::VR::GetVRType(vr.c_str()));
        if (dict != gdcm::VR::INVALID && dict != gdcm::VR::UN && !dict.Compatible(file_vr)) {
          return "element " + tag_text(*e) + " is " + vr + ", the dictionary's " +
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

}  // namespace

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

}  // namespace bsr::io::detail
