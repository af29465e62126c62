#include "atomic_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"

namespace bsr::app {

namespace fs = std::filesystem;

void write_file_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path tmp =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write (" + tmp.string() + ")");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path + ": writing failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(path + ": cannot replace the file: " + ec.message());
  }
}

std::string read_file(const std::string& path, const char* what) {
  return io::read_text_file(path, what, io::kMaxDocumentBytes);
}

}  // namespace bsr::app
