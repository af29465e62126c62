#pragma once
// Shared by the reader tests: the real data folder, and a fixture that writes bad files into
// a private temporary folder (support/temp_dir_test.hpp) and expects a reader to refuse them
// with one clear line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bsr/error.hpp"
#include "support/temp_dir_test.hpp"

namespace bsr::test {

inline const std::filesystem::path kData = BSR_SHARED_DATA_DIR;

class BadFiles : public TempDirTest {
 protected:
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
};

}  // namespace bsr::test
