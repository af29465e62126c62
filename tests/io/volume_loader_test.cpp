// Loading by file name, and pairing a label map with intensities of the same grid.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "bsr/error.hpp"
#include "bsr_io/volume_loader.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

TEST(VolumeLoader, PairsLabelsWithIntensitiesOfTheSameGridAndRefusesOthers) {
  const fs::path head = kData / "nrrd" / "head_mr_u8_raw.nrrd";
  const fs::path frog = kData / "frog" / "frog.seg.nrrd";
  if (!fs::exists(head) || !fs::exists(frog)) GTEST_SKIP() << "no ../shared/data";
  io::ReadOptions as_labels;
  as_labels.role = io::Role::Labels;
  // The head's own bytes as labels, with its float copy as intensities: one grid.
  const auto labels = io::load_volume(head.string(), as_labels);
  const auto intensity = io::load_volume((kData / "nrrd" / "head_mr_f32_gzip.nrrd").string());
  const Volume paired = io::pair_volumes(labels, intensity);
  EXPECT_EQ(paired.labels.size(), paired.intensity.size());
  EXPECT_NO_THROW(paired.validate());
  // The frog's labels on the head's grid: refused, naming both files and both grids.
  const auto frog_labels = io::load_volume(frog.string());
  try {
    io::pair_volumes(frog_labels, intensity);
    ADD_FAILURE() << "grids that differ were paired";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("frog.seg.nrrd (500x470x136"), std::string::npos) << msg;
    EXPECT_NE(msg.find("head_mr_f32_gzip.nrrd (48x62x42"), std::string::npos) << msg;
  }
  EXPECT_THROW(io::load_volume("scan.dcm"), Error);
}

// Two grids that differ only in their axes' directions: the refusal says how (the sizes,
// spacings and origins it printed were the same, 2026-12-25).
TEST(VolumeLoader, GridsThatDifferInTheirAxesSaySo) {
  io::LoadedVolume labels, intensity;
  labels.path = "labels.nrrd";
  labels.is_label_map = true;
  intensity.path = "intensity.nrrd";
  for (io::LoadedVolume* v : {&labels, &intensity}) {
    v->volume.dims[0] = v->volume.dims[1] = v->volume.dims[2] = 2;
  }
  labels.volume.labels.assign(8, 1);
  intensity.volume.intensity.assign(8, 1.0f);
  intensity.volume.direction =
      glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1));
  try {
    io::pair_volumes(labels, intensity);
    ADD_FAILURE() << "grids with other axes were paired";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("axes LPS) and intensities"), std::string::npos) << msg;
    EXPECT_NE(msg.find("axes PLS) are not on the same grid"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace bsr::test
