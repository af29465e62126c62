// libFuzzer target: the VTK legacy header path of bsr::io::read_vtk_image (pre-check, VTK's
// reader with its events observed, the result checks). Read or refused with bsr::Error only.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <vtkObject.h>

#include "bsr/error.hpp"
#include "bsr_io/vtk_image_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {
    vtkObject::GlobalWarningDisplayOff();  // the observer still sees every event
    return true;
  }();
  (void)quiet;
  // A private folder: a fuzzed `data file:` may only name files beside the input.
  static const std::string path = [] {
    const auto dir =
        std::filesystem::temp_directory_path() / ("bsr_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / "input.vtk").string();
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  bsr::io::ReadOptions options;
  options.max_voxels = std::uint64_t{1} << 22;
  try {
    bsr::io::read_vtk_image(path, options);
  } catch (const bsr::Error&) {
  }
  return 0;
}
