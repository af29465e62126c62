// A loader without OpenCV, Qt or rendering, small enough for valgrind memcheck (which cannot
// start bsr-viewer). `bsr_load_harness FILE...` loads each and prints its voxels' checksum, so
// every voxel is read and a byte left uninitialised by a reader is a memcheck error.
// `bsr_load_harness --short-data DIR` writes the short and missing-data cases into DIR first
// (one per format), loads them, and fails unless each is refused and each whole twin loads.
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/volume_loader.hpp"

namespace {

namespace fs = std::filesystem;

// Loads one file; returns true when it loaded. The checksum depends on every voxel.
bool load(const std::string& path) {
  try {
    bsr::io::ReadOptions o;
    o.role = bsr::io::Role::Labels;
    const auto v = bsr::io::load_volume(path, o);
    std::uint64_t sum = 0;
    for (std::uint16_t l : v.volume.labels) sum = sum * 31 + l;
    std::printf("ok %s: %zu voxels, checksum %llu\n", path.c_str(), v.volume.labels.size(),
                static_cast<unsigned long long>(sum));
    return true;
  } catch (const bsr::Error& e) {
    std::printf("refused %s\n", e.what());
    return false;
  }
}

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string zlib_of(const std::string& data) {
  std::string out(compressBound(data.size()), '\0');
  uLongf n = out.size();
  compress2(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(data.data()),
            data.size(), 9);
  out.resize(n);
  return out;
}

// Each case: a whole file and its short twin, by format.
int short_data(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string voxels(4 * 3 * 2, '\1');
  const std::string mha =
      "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n";
  const std::string legacy =
      "# vtk DataFile Version 3.0\nh\n%s\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 1 "
      "1\nORIGIN 0 0 0\n"
      "POINT_DATA 24\nSCALARS l unsigned_char 1\nLOOKUP_TABLE default\n";
  auto legacy_as = [&](const char* mode) {
    std::string s = legacy;
    s.replace(s.find("%s"), 2, mode);
    return s;
  };
  const std::string nrrd = "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 4 3 2\n";
  std::vector<std::pair<std::string, std::string>> cases = {
      {"raw.mha", mha + "ElementDataFile = LOCAL\n" + voxels},
      {"zlib.mha", mha + "CompressedData = True\nCompressedDataSize = " +
                       std::to_string(zlib_of(voxels).size()) + "\nElementDataFile = LOCAL\n" +
                       zlib_of(voxels)},
      {"upper.vtk", legacy_as("BINARY") + voxels},
      {"lower.vtk", legacy_as("binary") + voxels},
      {"raw.nrrd", nrrd + "encoding: raw\n\n" + voxels},
  };
  int wrong = 0;
  for (const auto& [name, whole] : cases) {
    put(dir / name, whole);
    put(dir / ("short_" + name), whole.substr(0, whole.size() - 5));
    if (!load((dir / name).string())) ++wrong;
    if (load((dir / ("short_" + name)).string())) ++wrong;
  }
  // A pattern naming files that are not there.
  put(dir / "pattern.mhd", mha + "ElementDataFile = slice%03d.raw 1 2 1\n");
  if (load((dir / "pattern.mhd").string())) ++wrong;
  std::printf("%d passed, %d failed\n", static_cast<int>(2 * cases.size() + 1) - wrong, wrong);
  return wrong == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--short-data") == 0) return short_data(argv[2]);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bsr_load_harness FILE... | --short-data DIR\n");
    return 2;
  }
  for (int i = 1; i < argc; ++i) load(argv[i]);
  return 0;
}
