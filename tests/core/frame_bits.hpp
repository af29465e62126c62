#pragma once
// The core tests' one check that two frames are the same bits: colour, frontmost substance,
// voxel, depth and, where the frames have them, normals (compared as bytes, so -0 and NaN
// payloads count too).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "bsr/renderer.hpp"

namespace bsr::test {

inline void expect_same_bits(const Frame& a, const Frame& b, const std::string& what = {}) {
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  EXPECT_TRUE(a.rgba == b.rgba) << what;
  EXPECT_TRUE(a.substance == b.substance) << what;
  EXPECT_TRUE(a.voxel == b.voxel) << what;
  ASSERT_EQ(a.depth_mm.size(), b.depth_mm.size()) << what;
  if (!a.depth_mm.empty()) {  // memcmp may not be given an empty vector's null data()
    EXPECT_EQ(0,
              std::memcmp(a.depth_mm.data(), b.depth_mm.data(), a.depth_mm.size() * sizeof(float)))
        << what;
  }
  ASSERT_EQ(a.normal.size(), b.normal.size()) << what;
  if (!a.normal.empty()) {
    EXPECT_EQ(0, std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(glm::vec3)))
        << what;
  }
}

}  // namespace bsr::test
