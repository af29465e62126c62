#pragma once
// A fixture with a private temporary folder per test (named by the process, the suite and the
// test, removed after it), and a helper that writes a file there: for the tests that make
// their own files, good or hostile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace bsr::test {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("bsr_" + std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" +
           info->name());
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  // Writes `text` to dir/name as it is (binary) and returns the path.
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }

  std::filesystem::path dir;
};

}  // namespace bsr::test
