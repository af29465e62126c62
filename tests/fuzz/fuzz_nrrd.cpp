// libFuzzer target: the NRRD header, Slicer segment metadata and data-size paths of
// bsr::io::read_nrrd. Every input must be read or refused with bsr::Error; anything else
// (a crash, an abort, another exception, a sanitizer report) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bsr/error.hpp"
#include "bsr_io/nrrd_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A private folder: a fuzzed `data file:` may only name files beside the input.
  static const std::string path = [] {
    const auto dir =
        std::filesystem::temp_directory_path() / ("bsr_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / "input.seg.nrrd").string();
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  bsr::io::ReadOptions options;
  options.max_voxels = std::uint64_t{1} << 22;  // keep each run small
  try {
    bsr::io::read_nrrd(path, options);
  } catch (const bsr::Error&) {
  }
  return 0;
}
