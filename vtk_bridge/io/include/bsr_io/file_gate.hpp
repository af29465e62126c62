#pragma once
// The one gate every file the program reads goes through: volumes, the data files a header
// names, colour tables, sessions, presets, pose logs, ArUco configurations, intrinsics and
// videos. A file is opened first and the open descriptor checked (fstat: a regular file, so
// a FIFO, a device such as /dev/zero or a directory is refused before a byte is read, and
// nothing can swap the file between the check and the read); text is read with a bound fit
// for its kind; a data file named by a header must resolve, links followed, inside the
// header's folder. Libraries that open files by name are handed `proc_path()`, the checked
// descriptor itself, never the name again.
//
// Every failure is a bsr::Error of one line: the file, then the fault, any value from the
// file quoted and cut at 80 characters (`quote`).
#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace bsr::io {

// Bounds by kind of file.
inline constexpr std::uint64_t kMaxDocumentBytes = std::uint64_t{16} << 20;  // JSON, tables
inline constexpr std::size_t kMaxLineBytes = 4096;  // a pose-log or colour-table line
inline constexpr int kMaxJsonDepth = 64;
// A volume's voxels, whatever its format (2^31: a 1290^3 grid).
inline constexpr std::uint64_t kMaxVoxels = std::uint64_t{1} << 31;

// A value from a file as a message shows it: in single quotes, control characters as '?',
// cut to `max` characters with "..." when longer.
std::string quote(std::string_view value, std::size_t max = 80);

// A name from a file (a segment's, a colour table's label) as the viewer shows and saves it:
// valid UTF-8 with every control character, and every byte that is not UTF-8 (a Latin-1
// name, a cut sequence, an overlong form or a surrogate), replaced by U+FFFD. A raw name
// could move a terminal's cursor or recolour it, and nlohmann-json refuses to write a
// session holding bytes that are not UTF-8.
std::string display_text(std::string_view value);

// Throws bsr::Error("PATH: WHAT"); PATH is cut like a quoted value when absurdly long.
[[noreturn]] void fail(const std::string& path, const std::string& what);

// An open regular file, read by offset. Moves, does not copy; closes on destruction.
class File {
 public:
  // Opens (a link to a regular file is followed) without blocking on a FIFO, and refuses
  // anything fstat does not call a regular file. `what` names the kind of file in messages
  // ("session", "data file").
  static File open(const std::string& path, const char* what);

  File() = default;
  File(File&& other) noexcept;
  File& operator=(File&& other) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  // The size fstat gave when the file was opened.
  std::uint64_t size() const { return size_; }
  // "/proc/self/fd/N": the same open file for a library that takes a name.
  std::string proc_path() const;

  // Up to n bytes at offset; fewer only at the end of the file.
  std::size_t read_at(std::uint64_t offset, void* dst, std::size_t n) const;
  // Exactly n bytes at offset, or fails naming the file ("ends early").
  void read_exact(std::uint64_t offset, void* dst, std::size_t n) const;
  // The whole file if it holds at most `limit` bytes (the descriptor is read to its end, so
  // a size fstat got wrong cannot make it read more); fails naming the limit otherwise.
  std::string read_all(std::uint64_t limit) const;

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string path_;
};

// Refuses an allocation of `bytes` for `path`'s data when the machine has not that much
// memory available (MemAvailable), so a real but oversized file fails with one line instead of
// std::bad_alloc, or the kernel's OOM killer, halfway.
void check_allocation(const std::string& path, std::uint64_t bytes);

// A data file named by the header at `header_path`: a relative name, which must not be
// absolute or hold "..", and whose real path (links resolved) lies in the header's folder.
File open_beside(const std::string& header_path, const std::string& name, const char* what);
// The part of open_beside that needs no file system: not empty, not absolute, no "..".
void check_relative_name(const std::string& header_path, const std::string& name, const char* what);

// A private folder of links to open files (/proc/self/fd/N), for a library that wants a name
// with the right extension, or data files beside their header: it opens exactly the files
// checked, however the names on disk change meanwhile. Removed with everything in it.
class LinkFolder {
 public:
  LinkFolder();
  ~LinkFolder();
  LinkFolder(const LinkFolder&) = delete;
  LinkFolder& operator=(const LinkFolder&) = delete;
  // The path of `name` (relative, checked by the caller) in the folder, a link to `file`.
  std::string add(const std::string& name, const File& file);

 private:
  std::string dir_;
};

// A text document (session, preset, configuration, colour table): opened through the gate,
// at most `limit` bytes.
std::string read_text_file(const std::string& path, const char* what,
                           std::uint64_t limit = kMaxDocumentBytes);

// JSON with nesting at most kMaxJsonDepth; parse errors (and numbers out of range) become one
// line naming the file and the byte.
nlohmann::json parse_json(const std::string& text, const std::string& path, const char* what);

// Reads a file line by line (ends at \n; a trailing \r is dropped), each line at most
// `max_line` bytes: memory stays with one line, however large the file.
class LineReader {
 public:
  LineReader(const std::string& path, const char* what, std::size_t max_line = kMaxLineBytes);
  // The next line, false at the end of the file. Fails naming the line when it is too long.
  bool next(std::string& line);
  std::size_t line_number() const { return line_; }
  const File& file() const { return file_; }

 private:
  File file_;
  std::string buffer_;
  std::size_t start_ = 0;
  std::uint64_t offset_ = 0;
  std::size_t line_ = 0;
  std::size_t max_line_;
  bool eof_ = false;
};

// Runs `step` and turns whatever it throws into one bsr::Error naming `path`: a bsr::Error
// that already names it passes, one that does not gets the name, std::bad_alloc becomes "not
// enough memory", any other std::exception its (quoted) message.
template <typename F>
auto guard_file(const std::string& path, F&& step) -> decltype(step());

namespace detail {
[[noreturn]] void rethrow_for(const std::string& path);
}

template <typename F>
auto guard_file(const std::string& path, F&& step) -> decltype(step()) {
  try {
    return step();
  } catch (...) {
    detail::rethrow_for(path);
  }
}

}  // namespace bsr::io
