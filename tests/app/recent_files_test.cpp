// File > Open recent's list (app/src/recent_files.hpp): newest first, no duplicates, at most
// ten, kept across runs in a file written atomically, files only (the phantom is not one).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "recent_files.hpp"
#include "support/temp_dir_test.hpp"

namespace bsr::app {
namespace {

namespace fs = std::filesystem;

class Recent : public test::TempDirTest {
 protected:
  static RecentEntry scene(const std::string& labels, const std::string& intensity = {}) {
    SceneOptions o;
    o.files = {labels};
    o.intensity = intensity;
    const auto e = recent_entry_for(o);
    EXPECT_TRUE(e.has_value());
    return e.value_or(RecentEntry{});
  }
};

TEST_F(Recent, NewestFirstWithoutDuplicatesAndAtMostTen) {
  RecentFiles r((dir / "recent.json").string());
  for (int i = 0; i < 12; ++i) r.add(scene("/data/scan" + std::to_string(i) + ".nrrd"));
  ASSERT_EQ(r.entries().size(), RecentFiles::kMax);
  EXPECT_EQ(r.entries().front().labels, "/data/scan11.nrrd");
  EXPECT_EQ(r.entries().back().labels, "/data/scan2.nrrd");
  // Opened again: moved up, not listed twice.
  r.add(scene("/data/scan5.nrrd"));
  ASSERT_EQ(r.entries().size(), RecentFiles::kMax);
  EXPECT_EQ(r.entries().front().labels, "/data/scan5.nrrd");
  EXPECT_EQ(std::count(r.entries().begin(), r.entries().end(), scene("/data/scan5.nrrd")), 1);
  // The same labels with an intensity image is another entry.
  r.add(scene("/data/scan5.nrrd", "/data/t1.nii.gz"));
  EXPECT_EQ(r.entries()[0].label(), "scan5.nrrd + t1.nii.gz");
  EXPECT_EQ(r.entries()[1].label(), "scan5.nrrd");
}

// A name that is not UTF-8 (Latin-1 "caf\xe9") is kept whole: before 2026-12-25 its entry
// made every later save of the list fail.
TEST_F(Recent, NamesThatAreNotUtf8AreKeptWhole) {
  const std::string path = (dir / "recent.json").string();
  {
    RecentFiles r(path);
    r.add(scene("/data/caf\xe9.nrrd", "/data/t\xc3\xa9.nii"));
    r.add(scene("/data/plain.nrrd"));
  }
  RecentFiles back(path);
  back.load();
  ASSERT_EQ(back.entries().size(), 2u);
  EXPECT_EQ(back.entries()[0].labels, "/data/plain.nrrd");
  EXPECT_EQ(back.entries()[1].labels, "/data/caf\xe9.nrrd");
  EXPECT_EQ(back.entries()[1].intensity, "/data/t\xc3\xa9.nii");
}

TEST_F(Recent, KeptAcrossRunsInItsFile) {
  const std::string path = (dir / "config" / "bsr-viewer" / "recent.json").string();
  {
    RecentFiles r(path);
    r.load();
    r.add(scene("/data/a.seg.nrrd"));
    r.add(recent_session("/data/plan.json"));
    r.add(scene("/data/b.nrrd", "/data/b_t1.nrrd"));
    // A DICOM folder as the intensity image keeps which of its series.
    SceneOptions dicom;
    dicom.files = {"/data/c.seg.nrrd"};
    dicom.intensity = "/data/ct_folder";
    dicom.dicom_series = "1.2.3.4";
    r.add(*recent_entry_for(dicom));
  }
  RecentFiles again(path);
  again.load();
  ASSERT_EQ(again.entries().size(), 4u);
  EXPECT_EQ(again.entries()[0].scene().dicom_series, "1.2.3.4");
  EXPECT_EQ(again.entries()[0].scene().intensity, "/data/ct_folder");
  EXPECT_EQ(again.entries()[1], scene("/data/b.nrrd", "/data/b_t1.nrrd"));
  EXPECT_EQ(again.entries()[2].session, "/data/plan.json");
  EXPECT_EQ(again.entries()[2].label(), "plan.json (session)");
  EXPECT_EQ(again.entries()[3].scene().files.at(0), "/data/a.seg.nrrd");
  // Written by rename: no temporary file is left beside it.
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(fs::path(path).parent_path())) {
    (void)f;
    ++files;
  }
  EXPECT_EQ(files, 1u);
  again.clear();
  RecentFiles cleared(path);
  cleared.load();
  EXPECT_TRUE(cleared.entries().empty());
}

TEST_F(Recent, FilesOnlyAndTheirPathsMadeAbsolute) {
  SceneOptions phantom;
  phantom.phantom = true;
  EXPECT_FALSE(recent_entry_for(phantom).has_value());
  const fs::path here = fs::current_path();
  const RecentEntry e = scene("scan.nrrd", "sub/t1.nrrd");
  EXPECT_EQ(e.labels, (here / "scan.nrrd").string());
  EXPECT_EQ(e.intensity, (here / "sub" / "t1.nrrd").string());
  EXPECT_EQ(recent_session("s.json").session, (here / "s.json").string());
  // Without a path the list is kept in memory only: nothing is written anywhere.
  RecentFiles memory("");
  memory.load();
  memory.add(e);
  EXPECT_EQ(memory.entries().size(), 1u);
}

}  // namespace
}  // namespace bsr::app
