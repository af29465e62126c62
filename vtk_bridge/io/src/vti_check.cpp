// VTK XML ImageData (.vti): extents, block headers and compressed blocks checked.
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

// --- VTK XML ImageData --------------------------------------------------------------------

namespace {

struct Tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t end = 0;  // just past '>'
  bool closed = false;  // <.../>
};

// The next element tag from `pos` (comments, declarations and closing tags skipped), or an
// empty name at the end. Attribute values in single or double quotes, as XML allows.
Tag next_tag(const std::string& path, const std::string& s, std::size_t pos, std::size_t limit) {
  for (;;) {
    const auto lt = s.find('<', pos);
    if (lt == std::string::npos || lt >= limit) return {};
    if (s.compare(lt, 4, "<!--") == 0) {
      const auto e = s.find("-->", lt);
      if (e == std::string::npos) fail(path, "an XML comment is not closed");
      pos = e + 3;
      continue;
    }
    if (lt + 1 < s.size() && (s[lt + 1] == '?' || s[lt + 1] == '!' || s[lt + 1] == '/')) {
      const auto e = s.find('>', lt);
      if (e == std::string::npos) fail(path, "an XML tag is not closed");
      pos = e + 1;
      continue;
    }
    Tag t;
    std::size_t i = lt + 1;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_'))
      t.name += s[i++];
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size()) fail(path, "the XML tag <" + t.name + "> is not closed");
      if (s[i] == '>') {
        t.end = i + 1;
        return t;
      }
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '>') {
        t.end = i + 2;
        t.closed = true;
        return t;
      }
      std::string key;
      while (i < s.size() && s[i] != '=' && !std::isspace(static_cast<unsigned char>(s[i])) &&
             s[i] != '>')
        key += s[i++];
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || s[i] != '=') fail(path, "XML attribute " + quote(key) + " has no value");
      ++i;
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || (s[i] != '"' && s[i] != '\''))
        fail(path, "XML attribute " + quote(key) + " is not quoted");
      const char q = s[i++];
      const auto e = s.find(q, i);
      if (e == std::string::npos) fail(path, "XML attribute " + quote(key) + " is not closed");
      t.attributes[key] = s.substr(i, e - i);
      i = e + 1;
    }
  }
}

std::size_t xml_type_size(const std::string& t) {
  if (t == "Int8" || t == "UInt8" || t == "Char" || t == "UChar") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  return 0;
}

int b64(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decodes base64 characters [from, from + chars) of s, white space skipped; '=' ends it.
std::string base64(const std::string& path, const std::string& s, std::size_t from,
                   std::size_t chars) {
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (std::size_t i = from; i < std::min(s.size(), from + chars); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (std::isspace(c)) continue;
    if (c == '=') break;
    const int v = b64(c);
    if (v < 0) fail(path, "base64 data hold " + quote(std::string(1, static_cast<char>(c))));
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

struct BlockReader {
  const std::string& path;
  std::size_t word;  // 4 (UInt32) or 8 (UInt64)
  bool swap;
  std::uint64_t at(const std::string& bytes, std::size_t i) const {
    if ((i + 1) * word > bytes.size()) fail(path, "a data array's block header is cut short");
    unsigned char b[8] = {};
    std::memcpy(b, bytes.data() + i * word, word);
    if (swap) std::reverse(b, b + word);
    if (word == 4) {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    std::uint64_t v;
    std::memcpy(&v, b, 8);
    return v;
  }
};

// One binary data array: `raw` true when its bytes are there as they are (appended raw),
// false when base64 (inline binary, appended base64). Starts at `from` in s.
void check_binary_array(const std::string& path, const std::string& s, std::size_t from,
                        std::size_t limit, bool raw, bool compressed, const BlockReader& br,
                        std::uint64_t expected, const std::string& name) {
  const std::string where = "data array " + quote(name, 40);
  auto bytes_at = [&](std::size_t offset_bytes, std::size_t n) -> std::string {
    // Raw: bytes straight from s; base64: decode just enough characters.
    if (raw) {
      if (from + offset_bytes + n > limit) fail(path, where + " ends early (truncated?)");
      return s.substr(from + offset_bytes, n);
    }
    const std::string d = base64(path, s, from, ((offset_bytes + n + 2) / 3) * 4 + 64);
    if (d.size() < offset_bytes + n) fail(path, where + " ends early (truncated?)");
    return d.substr(offset_bytes, n);
  };
  if (!compressed) {
    const std::uint64_t declared = br.at(bytes_at(0, br.word), 0);
    if (declared != expected) {
      fail(path, where + " declares " + std::to_string(declared) + " bytes, its extent holds " +
                     std::to_string(expected));
    }
    if (raw) {
      if (from + br.word + declared > limit) fail(path, where + " ends early (truncated?)");
    } else {
      std::size_t chars = 0;
      for (std::size_t i = from; i < limit && b64(static_cast<unsigned char>(s[i])) >= 0; ++i)
        ++chars;
      if (chars * 3 / 4 + 2 < br.word + declared) fail(path, where + " ends early (truncated?)");
    }
    return;
  }
  // [nblocks][block size][last block size][compressed size of each block], then the blocks.
  const std::string h3 = bytes_at(0, 3 * br.word);
  const std::uint64_t blocks = br.at(h3, 0), block = br.at(h3, 1), last = br.at(h3, 2);
  if (blocks > (std::uint64_t{1} << 24) || (blocks > 0 && block == 0)) {
    fail(path, where + " has a block header of " + std::to_string(blocks) + " blocks of " +
                   std::to_string(block) + " bytes");
  }
  const std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block + (last ? last : block);
  if (total != expected || last > block) {
    fail(path, where + " declares " + std::to_string(total) +
                   " bytes in its blocks, its extent holds " + std::to_string(expected));
  }
  const std::size_t header_bytes = static_cast<std::size_t>((3 + blocks) * br.word);
  std::string header;
  std::string data;
  if (raw) {
    header = bytes_at(0, header_bytes);
  } else {
    // The header is a base64 stream of its own, the blocks another after it.
    const std::size_t header_chars = ((header_bytes + 2) / 3) * 4;
    header = base64(path, s, from, header_chars);
    if (header.size() < header_bytes) fail(path, where + "'s block header is cut short");
    std::size_t e = from + header_chars;
    while (e < limit && b64(static_cast<unsigned char>(s[e])) >= 0) ++e;
    while (e < limit && s[e] == '=') ++e;
    data = base64(path, s, from + header_chars, e - from - header_chars);
  }
  std::uint64_t offset = raw ? header_bytes : 0;
  for (std::uint64_t i = 0; i < blocks; ++i) {
    const std::uint64_t csize = br.at(header, static_cast<std::size_t>(3 + i));
    const std::uint64_t usize = i + 1 == blocks && last ? last : block;
    const std::string& src = raw ? s : data;
    const std::size_t base = raw ? from : 0;
    const std::size_t end = raw ? limit : data.size();
    if (base + offset + csize > end)
      fail(path, where + "'s compressed blocks end early (truncated?)");
    inflate_buffer(reinterpret_cast<const unsigned char*>(src.data()) + base + offset,
                   static_cast<std::size_t>(csize), Codec::Zlib, usize, nullptr, path,
                   "compressed blocks");
    offset += csize;
  }
}

std::array<long long, 6> extent_of(const std::string& path, const std::string& text,
                                   const char* what) {
  const auto w = words(text);
  if (w.size() != 6)
    fail(path, std::string(what) + " " + quote(text) + " is not six whole numbers");
  std::array<long long, 6> e{};
  for (int i = 0; i < 6; ++i) {
    e[i] = whole(path, w[i], what);
    if (std::llabs(e[i]) > (1LL << 40))
      fail(path, std::string(what) + " " + quote(text) + " is out of range");
  }
  return e;
}

}  // namespace

void check_vti(const File& file, const ReadOptions& options) {
  const std::string& path = file.path();
  check_allocation(path, file.size());
  const std::string s = file.read_all(std::numeric_limits<std::uint64_t>::max());
  // The XML part ends where appended data begin (their bytes may hold '<').
  std::size_t xml_end = s.size();
  std::size_t appended = std::string::npos;
  bool appended_raw = true;
  Tag root = next_tag(path, s, 0, s.size());
  if (root.name != "VTKFile") fail(path, "not a VTK XML file (no <VTKFile>)");
  if (root.attributes["type"] != "ImageData") {
    fail(path, "is a VTK XML " + quote(root.attributes["type"]) + " file, not ImageData");
  }
  const std::string header_type =
      root.attributes.count("header_type") ? root.attributes["header_type"] : "UInt32";
  if (header_type != "UInt32" && header_type != "UInt64")
    fail(path, "header_type " + quote(header_type) + " is not UInt32 or UInt64");
  // VTK's default byte order, when the file names none, is the machine's (vtkXMLReader).
  const std::string order =
      root.attributes.count("byte_order") ? root.attributes["byte_order"] : "LittleEndian";
  if (order != "LittleEndian" && order != "BigEndian")
    fail(path, "byte_order " + quote(order) + " is not LittleEndian or BigEndian");
  const std::string compressor = root.attributes["compressor"];
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor") {
    fail(path, "compressor " + quote(compressor) + " is not read (vtkZLibDataCompressor is)");
  }
  const BlockReader br{path, header_type == "UInt64" ? 8u : 4u, order == "BigEndian"};
  if (const auto a = s.find("<AppendedData"); a != std::string::npos) {
    const Tag t = next_tag(path, s, a, s.size());
    const std::string enc = t.attributes.count("encoding") ? t.attributes.at("encoding") : "raw";
    if (enc != "raw" && enc != "base64")
      fail(path, "AppendedData encoding " + quote(enc) + " is not raw or base64");
    appended_raw = enc == "raw";
    const auto u = s.find('_', t.end);
    if (u == std::string::npos) fail(path, "AppendedData has no '_' before its data");
    appended = u + 1;
    xml_end = a;
  }
  if (s.find('\0') < xml_end) fail(path, "the XML holds a NUL byte");
  std::array<long long, 6> whole_extent{};
  bool have_image = false;
  std::array<long long, 6> piece{};
  bool in_piece = false;
  std::uint64_t points = 0, cells = 0;
  bool point_data = true;
  int arrays = 0;
  for (std::size_t pos = root.end;;) {
    Tag t = next_tag(path, s, pos, xml_end);
    if (t.name.empty()) break;
    pos = t.end;
    if (t.name == "ImageData") {
      if (!t.attributes.count("WholeExtent")) fail(path, "no WholeExtent in the ImageData header");
      whole_extent = extent_of(path, t.attributes["WholeExtent"], "WholeExtent");
      long long d[3];
      for (int a = 0; a < 3; ++a) d[a] = whole_extent[2 * a + 1] - whole_extent[2 * a] + 1;
      checked_count(path, d, options);
      for (const char* key : {"Origin", "Spacing", "Direction"}) {
        if (!t.attributes.count(key)) continue;
        for (const auto& w : words(t.attributes[key])) real(path, w, key);
      }
      have_image = true;
    } else if (t.name == "Piece") {
      if (!have_image) fail(path, "a Piece before ImageData");
      piece = t.attributes.count("Extent") ? extent_of(path, t.attributes["Extent"], "Piece Extent")
                                           : whole_extent;
      long long d[3], c[3];
      for (int a = 0; a < 3; ++a) {
        if (piece[2 * a] < whole_extent[2 * a] || piece[2 * a + 1] > whole_extent[2 * a + 1]) {
          fail(path,
               "a Piece's Extent " + quote(t.attributes["Extent"]) + " leaves the WholeExtent");
        }
        d[a] = piece[2 * a + 1] - piece[2 * a] + 1;
        c[a] = std::max<long long>(d[a] - 1, 1);
      }
      points = checked_count(path, d, options);
      cells = checked_count(path, c, options);
      in_piece = true;
    } else if (t.name == "PointData" || t.name == "CellData") {
      point_data = t.name == "PointData";
    } else if (t.name == "DataArray") {
      if (!in_piece) fail(path, "a DataArray outside a Piece");
      ++arrays;
      const std::string name = t.attributes["Name"];
      const std::string type = t.attributes["type"];
      const std::size_t size = xml_type_size(type);
      if (size == 0)
        fail(path, "data array " + quote(name, 40) + " has type " + quote(type) + ", not read");
      const long long comps =
          t.attributes.count("NumberOfComponents")
              ? whole(path, t.attributes["NumberOfComponents"], "NumberOfComponents")
              : 1;
      if (comps < 1 || comps > 64)
        fail(path,
             "data array " + quote(name, 40) + " has " + std::to_string(comps) + " components");
      const std::uint64_t values =
          (point_data ? points : cells) * static_cast<std::uint64_t>(comps);
      const std::uint64_t expected = values * size;
      const std::string format = t.attributes["format"];
      if (format == "appended") {
        if (appended == std::string::npos)
          fail(path, "data array " + quote(name, 40) + " is appended but there is no AppendedData");
        const long long offset = whole(path, t.attributes["offset"], "offset");
        if (offset < 0 || static_cast<std::uint64_t>(offset) >= s.size() - appended) {
          fail(path, "data array " + quote(name, 40) + "'s offset " + std::to_string(offset) +
                         " is outside the appended data");
        }
        check_binary_array(path, s, appended + static_cast<std::size_t>(offset), s.size(),
                           appended_raw, !compressor.empty(), br, expected, name);
      } else if (format == "binary" || format == "ascii") {
        if (t.closed) fail(path, "data array " + quote(name, 40) + " holds no data");
        const auto close = s.find("</DataArray>", t.end);
        if (close == std::string::npos || close > xml_end)
          fail(path, "data array " + quote(name, 40) + " is not closed");
        if (format == "ascii") {
          std::uint64_t tokens = 0;
          bool in = false;
          for (std::size_t i = t.end; i < close; ++i) {
            const bool sp = std::isspace(static_cast<unsigned char>(s[i])) != 0;
            tokens += (!sp && !in) ? 1 : 0;
            in = !sp;
          }
          if (tokens != values) {
            fail(path, "data array " + quote(name, 40) + " holds " + std::to_string(tokens) +
                           " ASCII values, its extent " + std::to_string(values));
          }
        } else {
          std::size_t b = t.end;
          while (b < close && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
          check_binary_array(path, s, b, close, false, !compressor.empty(), br, expected, name);
        }
        pos = close;
      } else {
        fail(path, "data array " + quote(name, 40) + " has format " + quote(format) +
                       ", not ascii, binary or appended");
      }
    }
  }
  if (!have_image) fail(path, "no ImageData element");
  if (arrays == 0) fail(path, "holds no data array");
}

}  // namespace bsr::io::detail
