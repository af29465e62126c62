// MetaImage headers and data files checked by MetaIO's rules (vtkmetaio::MetaImage).
#include "internal/vtk_formats.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "bsr_io/inflate.hpp"

namespace bsr::io::detail {

// --- MetaImage ----------------------------------------------------------------------------

namespace {

std::size_t meta_type_size(const std::string& t) {
  if (t == "MET_CHAR" || t == "MET_UCHAR") return 1;
  if (t == "MET_SHORT" || t == "MET_USHORT") return 2;
  if (t == "MET_INT" || t == "MET_UINT" || t == "MET_FLOAT") return 4;
  if (t == "MET_DOUBLE") return 8;
  return 0;
}

// A %d pattern as MetaIO expands it (sprintf), bounded: one conversion, width at most 10.
// The files a MetaImage pattern names, by MetaIO's own rules (vtkmetaio::MetaImage::ReadStream):
// "FORMAT" reads slices 1..Z, "FORMAT MIN" slices MIN..MIN+Z-1, "FORMAT MIN MAX" steps by
// (MAX - MIN) / Z in integer arithmetic, and "FORMAT MIN MAX STEP" by STEP; the count is capped
// at Z, the slices along the last axis. A step below 1 would make MetaIO divide by zero or never
// end, fewer files than slices would leave the rest of the volume uninitialised, and with more
// words MetaIO joins the name's pieces with strncat into a buffer of the first one's size.
std::vector<std::string> meta_pattern(const std::string& path, const std::vector<std::string>& w,
                                      long long slices) {
  const std::string& fmt = w[0];
  const auto pct = fmt.find('%');
  if (pct == std::string::npos || fmt.find('%', pct + 1) != std::string::npos) {
    fail(path, "ElementDataFile pattern " + quote(fmt) + " must hold exactly one %");
  }
  std::size_t j = pct + 1;
  while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) ++j;
  if (j >= fmt.size() || fmt[j] != 'd' || j - pct - 1 > 2 ||
      std::atoi(fmt.substr(pct + 1, j - pct - 1).c_str()) > 10) {
    fail(path, "ElementDataFile pattern " + quote(fmt) +
                   " may hold one conversion like %03d, at most 10 digits wide");
  }
  if (w.size() > 4) {
    fail(path, "ElementDataFile pattern " + quote(fmt) +
                   " has more than 'FORMAT MIN MAX STEP' (a name with spaces is not read)");
  }
  long long lo = 1, hi = slices, step = 1;
  if (w.size() >= 2) {
    lo = whole(path, w[1], "ElementDataFile minimum");
    hi = lo + slices - 1;
  }
  if (w.size() >= 3) {
    hi = whole(path, w[2], "ElementDataFile maximum");
    step = (hi - lo) / slices;
  }
  if (w.size() >= 4) step = whole(path, w[3], "ElementDataFile step");
  if (std::llabs(lo) > 1000000000 || std::llabs(hi) > 1000000000 || step > 1000000000) {
    fail(path, "ElementDataFile pattern numbers beyond +-10^9");
  }
  if (step < 1) {
    fail(path, "ElementDataFile pattern steps from " + std::to_string(lo) + " by " +
                   std::to_string(step) + (w.size() == 3 ? " ((MAX - MIN) / slices)" : "") +
                   "; MetaIO needs a step of 1 or more");
  }
  const long long count = hi < lo ? 0 : std::min((hi - lo) / step + 1, slices);
  if (count < slices) {
    fail(path, "ElementDataFile pattern names " + std::to_string(count) + " files for " +
                   std::to_string(slices) + " slices");
  }
  // The conversion checked above ("%d", "%03d"), and the name around it.
  const std::string spec = fmt.substr(pct, j + 1 - pct);
  const std::string before = fmt.substr(0, pct), after = fmt.substr(j + 1);
  std::vector<std::string> names;
  for (long long i = 0; i < count; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec.c_str(), static_cast<int>(lo + i * step));
    names.push_back(before + buf + after);
  }
  return names;
}

// The files a MetaImage LIST names, by MetaIO's rules: "LIST [D]" holds files of D dimensions
// (default and out-of-range values: NDims - 1), one name per line after the header, as many as
// the slabs of the axes above D. std::getline splits at '\n' only, MetaIO strips the trailing
// blanks and unprintable bytes but not the leading ones, and a last name without its '\n' is
// never read (the loop stops at end of file): such a name does not count here either.
std::vector<std::string> meta_list(const std::string& path, const std::vector<std::string>& w,
                                   const std::string& head, std::size_t start,
                                   const long long (&d)[3]) {
  long long file_dims = 2;
  if (w.size() > 1) {
    // MetaIO takes (int)atof of it and indexes by it: a negative value, or one no int holds,
    // would index before its arrays (found by fuzz_metaimage: "LIST 2777777777777").
    const long long v = whole(path, w[1], "ElementDataFile LIST dimension");
    if (v < 0 || v > 1000000) {
      fail(path, "ElementDataFile LIST dimension " + quote(w[1]) + " is not 0..3");
    }
    // "LIST 3" (files as deep as the volume) makes MetaIO read each file's share as
    // m_SubQuantity[3], past the three it set: no voxel is read and the volume is left
    // uninitialised (found by valgrind over the fuzz corpus).
    if (v == 3) fail(path, "ElementDataFile LIST 3 is not read by MetaIO (use LOCAL or a file)");
    if (v >= 1 && v <= 2) file_dims = v;
  }
  long long files = 1;
  for (long long a = file_dims; a < 3; ++a) files *= d[a];
  std::vector<std::string> names;
  for (std::size_t p = start; p < head.size() && static_cast<long long>(names.size()) < files;) {
    const auto e = head.find('\n', p);
    if (e == std::string::npos) break;
    std::string name = head.substr(p, e - p);
    p = e + 1;
    while (name.size() > 1 && (std::isspace(static_cast<unsigned char>(name.back())) ||
                               !std::isprint(static_cast<unsigned char>(name.back())))) {
      name.pop_back();
    }
    for (const char c : name) {
      if (!std::isprint(static_cast<unsigned char>(c)))
        fail(path, "ElementDataFile LIST name " + quote(name) + " holds an unprintable byte");
    }
    // An empty line would make MetaIO index its name at -1.
    if (name.find_first_not_of(" \t") == std::string::npos)
      fail(path, "ElementDataFile LIST holds an empty line");
    names.push_back(name);
  }
  if (static_cast<long long>(names.size()) < files) {
    fail(path, "ElementDataFile LIST names " + std::to_string(names.size()) + " of the " +
                   std::to_string(files) + " files it needs (each name ends with a newline)");
  }
  return names;
}

}  // namespace

MetaInfo check_metaimage(const File& file, const ReadOptions& options) {
  const std::string& path = file.path();
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), 1 << 20)), '\0');
  head.resize(file.read_at(0, head.data(), head.size()));
  // Keys lower-cased for lookup; each known key is checked below to be in MetaIO's own case.
  std::map<std::string, std::string> fields;
  std::size_t pos = 0, data_start = 0;
  std::vector<std::string> list;
  bool data_file_seen = false;
  while (pos < head.size()) {
    auto e = head.find_first_of("\r\n", pos);
    if (e == std::string::npos) e = head.size();
    const std::string line = head.substr(pos, e - pos);
    pos = e;
    if (pos < head.size() && head[pos] == '\r') ++pos;
    if (pos < head.size() && head[pos] == '\n') ++pos;
    if (line.size() > 4096) fail(path, "a header line is longer than 4096 characters");
    // MetaIO reads the header as C strings: a NUL would make it see another header than this.
    if (line.find('\0') != std::string::npos) fail(path, "a header line holds a NUL byte");
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      fail(path, "header line " + quote(line) + " is not KEY = VALUE");
    }
    std::string key = line.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(eq + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t") + 1);
    // MetaIO matches keys case-sensitively and would not see "compresseddata" (it would read
    // the compressed bytes as voxels): a known key in another case is refused, and so is a
    // key given twice (which of the two MetaIO takes is not what this check would take).
    static const char* const known[] = {"ObjectType",
                                        "NDims",
                                        "DimSize",
                                        "ElementSpacing",
                                        "ElementSize",
                                        "Offset",
                                        "Position",
                                        "Origin",
                                        "TransformMatrix",
                                        "Orientation",
                                        "Rotation",
                                        "ElementType",
                                        "ElementNumberOfChannels",
                                        "BinaryData",
                                        "CompressedData",
                                        "CompressedDataSize",
                                        "HeaderSize",
                                        "ElementDataFile"};
    for (const char* k : known) {
      if (lower(key) == lower(k) && key != k) {
        fail(path, "key " + quote(key) + " is not MetaIO's " + quote(k) +
                       " (MetaIO matches keys in their case)");
      }
    }
    if (!fields.emplace(lower(key), value).second)
      fail(path, "key " + quote(key) + " is given twice");
    if (lower(key) == "elementdatafile") {
      data_file_seen = true;
      data_start = pos;
      break;
    }
  }
  if (!data_file_seen) fail(path, "no ElementDataFile in the MetaImage header");
  auto get = [&](const char* k) { return fields.count(k) ? fields[k] : std::string(); };
  if (!get("objecttype").empty() && get("objecttype") != "Image")
    fail(path, "ObjectType " + quote(get("objecttype")) + " is not Image");
  const auto nd = whole(path, get("ndims"), "NDims");
  if (nd != 3) fail(path, "has " + std::to_string(nd) + " dimensions; a volume has 3");
  const auto dims = words(get("dimsize"));
  if (dims.size() != 3) fail(path, "DimSize " + quote(get("dimsize")) + " is not three sizes");
  long long d[3];
  for (int a = 0; a < 3; ++a) d[a] = whole(path, dims[a], "DimSize");
  const std::uint64_t n = checked_count(path, d, options);
  // MetaIO reads NDims numbers for each of these, from the words that follow, whatever line
  // they are on: fewer would make it take the next key for a number.
  for (const char* k : {"elementspacing", "elementsize", "offset", "position", "origin"}) {
    const auto w = words(get(k));
    if (!w.empty() && w.size() != 3) fail(path, std::string(k) + " is not three numbers");
    const bool size = k[0] == 'e';  // elementspacing, elementsize
    for (const auto& x : w) {
      // A spacing of 0 or below is no grid; this build's reader showed -1 as 1 mm, silently.
      if (!(real(path, x, k) > 0.0) && size) {
        fail(path, std::string(k) + " " + quote(x) + " is not positive");
      }
    }
  }
  for (const char* k : {"transformmatrix", "orientation", "rotation"}) {
    const auto w = words(get(k));
    if (w.empty()) continue;
    if (w.size() != 9) fail(path, std::string(k) + " is not nine numbers");
    const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < 9; ++i) {
      if (std::abs(real(path, w[static_cast<std::size_t>(i)], k) - id[i]) > 1e-9) {
        // VTK 9.1's MetaImage reader drops the orientation: refuse rather than misplace.
        fail(path, "has an oblique " + std::string(k) +
                       ", which this build's MetaImage reader would drop");
      }
    }
  }
  const std::string type = get("elementtype");
  const std::size_t size = meta_type_size(type);
  if (size == 0) fail(path, "ElementType " + quote(type) + " is not read (MET_CHAR .. MET_DOUBLE)");
  const std::string channels = get("elementnumberofchannels");
  if (!channels.empty() && whole(path, channels, "ElementNumberOfChannels") != 1) {
    fail(path, "has " + channels + " channels a voxel; a label map or intensity image has one");
  }
  const std::string binary = lower(get("binarydata"));
  if (!binary.empty() && binary != "true" && binary != "false")
    fail(path, "BinaryData " + quote(binary) + " is not True or False");
  if (binary == "false")
    fail(path, "holds ASCII data (BinaryData = False), which this reader does not take");
  const std::string compressed_s = lower(get("compresseddata"));
  const bool compressed = compressed_s == "true";
  const long long header_size =
      get("headersize").empty() ? 0 : whole(path, get("headersize"), "HeaderSize");
  if (header_size < -1) fail(path, "HeaderSize " + std::to_string(header_size) + " is negative");
  if (header_size == -1 && compressed) fail(path, "HeaderSize -1 with compressed data");
  const std::uint64_t needed = n * size;
  check_allocation(path, needed + 4 * n);

  MetaInfo info;
  const auto w = words(get("elementdatafile"));
  if (w.empty()) fail(path, "ElementDataFile is empty");
  std::vector<std::string> names;
  // MetaIO's order: the whole value LOCAL (three spellings), then anything that begins with
  // LIST, then anything holding a %, else one file name.
  const std::string value = get("elementdatafile");
  if (value == "LOCAL" || value == "Local" || value == "local") {
    // The data follow the header in this file.
  } else if (value.compare(0, 4, "LIST") == 0) {
    names = meta_list(path, w, head, data_start, d);
  } else if (value.find('%') != std::string::npos) {
    names = meta_pattern(path, w, d[2]);
  } else {
    names.push_back(value);
  }
  for (const auto& name : names) check_relative_name(path, name, "data file");
  for (const auto& name : names) {
    if (name.size() > 200)
      fail(path, "ElementDataFile name " + quote(name) + " is longer than 200 characters");
    info.data_files.emplace_back(name, open_beside(path, name, "data file"));
  }
  if (compressed && info.data_files.size() > 1)
    fail(path, "compressed data in several files are not read");
  // MetaIO inflates CompressedDataSize bytes and, without it, fails with a message on stderr
  // and the voxels left uninitialised: the size is required here.
  const std::string cs = get("compresseddatasize");
  if (compressed && cs.empty()) fail(path, "CompressedData = True without CompressedDataSize");
  const long long csize = compressed ? whole(path, cs, "CompressedDataSize") : 0;
  if (csize < 0) fail(path, "CompressedDataSize " + cs + " is negative");
  if (info.data_files.empty()) {
    if (compressed) {
      inflate_file(file, data_start, static_cast<std::uint64_t>(csize), Codec::GzipOrZlib, needed,
                   nullptr, "compressed data");
    } else {
      const std::uint64_t have =
          file.size() -
          std::min<std::uint64_t>(
              file.size(), data_start + static_cast<std::uint64_t>(std::max(0LL, header_size)));
      if (have < needed) {
        fail(path, "holds " + std::to_string(have) + " bytes of data, its " + std::to_string(n) +
                       " voxels need " + std::to_string(needed) + " (truncated?)");
      }
    }
  } else if (compressed) {
    const File& f = info.data_files.front().second;
    inflate_file(f, 0, static_cast<std::uint64_t>(csize), Codec::GzipOrZlib, needed, nullptr,
                 "compressed data");
  } else {
    // Every file holds an equal share; HeaderSize is skipped in each.
    const std::uint64_t share = needed / info.data_files.size();
    if (share * info.data_files.size() != needed) {
      fail(path, std::to_string(info.data_files.size()) + " data files do not divide its " +
                     std::to_string(needed) + " bytes");
    }
    for (const auto& [name, f] : info.data_files) {
      const std::uint64_t skip = header_size > 0 ? static_cast<std::uint64_t>(header_size) : 0;
      const std::uint64_t have = f.size() > skip ? f.size() - skip : 0;
      if (have < share) {
        fail(f.path(), "holds " + std::to_string(have) + " bytes of data, the header " + path +
                           " needs " + std::to_string(share) + " (truncated?)");
      }
    }
  }
  return info;
}

}  // namespace bsr::io::detail
