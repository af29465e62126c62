#pragma once
// Shared by the reader tests: the real data folder, and a fixture that writes bad files into
// a private temporary folder and expects a reader to refuse them with one clear line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bsr/error.hpp"

namespace bsr::test {

inline const std::filesystem::path kData = BSR_SHARED_DATA_DIR;

class BadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("bsr_bad_files_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }

  // The reader throws bsr::Error whose one line names the file and contains `needle`.
  template <typename Reader>
  void expect_refused(Reader&& read, const std::string& path, const std::string& needle) {
    try {
      read(path);
      ADD_FAILURE() << path << " was read; expected an error mentioning '" << needle << "'";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }

  std::filesystem::path dir;
};

}  // namespace bsr::test
