// VTK's readers, guarded: the frog as .vtk and .vti, a VTK 1.0 file, and bad files refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bsr/error.hpp"
#include "bsr_io/nrrd_reader.hpp"
#include "bsr_io/vtk_image_reader.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

TEST(VtkImageReader, FrogAsLegacyAndXmlMatchesTheNrrdVoxelForVoxel) {
  const fs::path seg = kData / "frog" / "frog.seg.nrrd";
  if (!fs::exists(seg)) GTEST_SKIP() << "no " << seg;
  const auto reference = io::read_nrrd(seg.string());
  io::ReadOptions labels;
  labels.role = io::Role::Labels;
  for (const char* name : {"frog_labels.vtk", "frog_labels.vti"}) {
    const auto v = io::read_vtk_image((kData / "frog" / name).string(), labels);
    EXPECT_TRUE(v.volume.labels == reference.volume.labels) << name;
    EXPECT_EQ(v.volume.spacing, reference.volume.spacing) << name;
    EXPECT_EQ(v.volume.origin, reference.volume.origin) << name;
  }
}

TEST(VtkImageReader, Version1FileWithAspectRatio) {
  const fs::path file = kData / "iron_protein_legacy.vtk";
  if (!fs::exists(file)) GTEST_SKIP() << "no " << file;
  const auto v = io::read_vtk_image(file.string());
  EXPECT_EQ(v.volume.dims[0], 68);
  EXPECT_EQ(v.volume.dims[2], 68);
  EXPECT_EQ(v.volume.spacing, glm::dvec3(1.0));  // ASPECT_RATIO 1.0 1.0 1.0
  EXPECT_EQ(v.scalar_type, ScalarType::UInt8);
  EXPECT_GT(v.max_value, v.min_value);
}

class BadVtk : public BadFiles {
 protected:
  void expect_refused(const std::string& path, const std::string& needle) {
    BadFiles::expect_refused([](const std::string& p) { io::read_vtk_image(p); }, path, needle);
  }
};

const std::string kLegacy = "# vtk DataFile Version 3.0\nbad\nBINARY\nDATASET STRUCTURED_POINTS\n";

TEST_F(BadVtk, RefusedWithAClearMessage) {
  expect_refused(write("empty.vtk", ""), "empty file");
  expect_refused(write("neg.vtk", kLegacy + "DIMENSIONS 10 -4 10\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                                            "POINT_DATA 400\nSCALARS s unsigned_char\n"),
                 "must be positive");
  expect_refused(write("poly.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n"),
                 "not STRUCTURED_POINTS");
  // Binary data cut to half of what the header announces.
  expect_refused(write("half.vtk", kLegacy +
                                       "DIMENSIONS 10 10 10\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                                       "POINT_DATA 1000\nSCALARS s unsigned_char\n"
                                       "LOOKUP_TABLE default\n" +
                                       std::string(500, '\1')),
                 "truncated");
  expect_refused(write("huge.vti",
                       "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\">\n"
                       "<ImageData WholeExtent=\"0 99999 0 99999 0 99999\">\n"),
                 "over the limit");
  expect_refused(write("oblique.mha",
                       "ObjectType = Image\nNDims = 3\n"
                       "TransformMatrix = 0 1 0 1 0 0 0 0 1\n"
                       "DimSize = 2 2 2\nElementType = MET_UCHAR\n"
                       "ElementDataFile = LOCAL\n12345678"),
                 "oblique");
  expect_refused(write("what.xyz", "data"), "not a format");
}

}  // namespace
}  // namespace bsr::test
