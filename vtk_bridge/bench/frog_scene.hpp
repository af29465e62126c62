#pragma once
// The frog (../shared/data/frog/frog.seg.nrrd) for the benchmarks, loaded once; null where
// ../shared/data is absent (each benchmark then skips).
#include <filesystem>
#include <optional>

#include "bsr_io/scene_loader.hpp"

namespace bsr::bench {

inline const io::LoadedScene* frog() {
  static const std::optional<io::LoadedScene> scene = []() -> std::optional<io::LoadedScene> {
    const std::filesystem::path path =
        std::filesystem::path(BSR_SHARED_DATA_DIR) / "frog" / "frog.seg.nrrd";
    if (!std::filesystem::exists(path)) return std::nullopt;
    io::SceneFiles files;
    files.labels = path.string();
    return io::load_scene(files);
  }();
  return scene ? &*scene : nullptr;
}

}  // namespace bsr::bench
