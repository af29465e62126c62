// libFuzzer targets, one per parser, built from this file with BSR_FUZZ_TARGET naming it
// (tests/fuzz/CMakeLists.txt). Every input must be read or refused with one bsr::Error line
// naming the file; anything else (a crash, an abort, another exception type, a sanitizer
// report, a line over the bound) is a finding.
//
// The input is written to a private folder as the target's file, and again as "a.raw",
// "b.raw" and "slice001.raw", so that headers in the corpus that name data files beside them
// reach the data paths too.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "bsr/error.hpp"

#if defined(BSR_FUZZ_SESSION) || defined(BSR_FUZZ_PRESET) || defined(BSR_FUZZ_ARUCO)
#include "aruco_config.hpp"
#include "preset.hpp"
#include "session.hpp"
#elif defined(BSR_FUZZ_POSE_LOG)
#include "bsr_tracking/pose_log.hpp"
#elif defined(BSR_FUZZ_COLOURS)
#include "bsr_io/colour_table.hpp"
#else
#include "bsr_io/volume_loader.hpp"
#endif

namespace {

#ifndef BSR_FUZZ_FILE
#error "BSR_FUZZ_FILE names the file the input is written to"
#endif

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("bsr_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void put(const std::string& name, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(folder() / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void read(const std::string& path) {
#if defined(BSR_FUZZ_SESSION)
  bsr::app::load_session(path);
#elif defined(BSR_FUZZ_PRESET)
  bsr::app::load_preset(path);
#elif defined(BSR_FUZZ_ARUCO)
  bsr::app::read_aruco_config(path);
#elif defined(BSR_FUZZ_POSE_LOG)
  bsr::tracking::read_pose_log(path);
#elif defined(BSR_FUZZ_COLOURS)
  bsr::io::read_colour_table(path);
#else
  bsr::io::ReadOptions options;
  options.max_voxels = std::uint64_t{1} << 22;  // keep each run small
  bsr::io::load_volume(path, options);
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (folder() / BSR_FUZZ_FILE).string();
  put(BSR_FUZZ_FILE, data, size);
  for (const char* beside : {"a.raw", "b.raw", "slice001.raw"}) put(beside, data, size);
  try {
    read(path);
  } catch (const bsr::Error& e) {
    const std::string m = e.what();
    // The one-line contract: the file named first, no line break, values cut short.
    if (m.find('\n') != std::string::npos || m.size() > path.size() + 600) {
      std::fprintf(stderr, "finding: a message breaks the one-line contract: %.2000s\n", m.c_str());
      std::abort();
    }
  }
  return 0;
}
