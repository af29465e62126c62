#include "bsr_io/file_gate.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bsr/error.hpp"

namespace bsr::io {

namespace {

namespace fs = std::filesystem;

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

std::string quote(std::string_view value, std::size_t max) {
  std::string out = "'";
  const std::size_t n = std::min(value.size(), max);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  out += value.size() > max ? "'..." : "'";
  return out;
}

std::string display_text(std::string_view value) {
  static constexpr char kReplacement[] = "\xEF\xBF\xBD";  // U+FFFD
  std::string out;
  out.reserve(value.size());
  const auto* b = reinterpret_cast<const unsigned char*>(value.data());
  const std::size_t n = value.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) {
        out += kReplacement;
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // The sequence's length and its first continuation byte's range (RFC 3629, table 3-7 of
    // the Unicode standard): this is what rules out overlong forms, surrogates and code points
    // past U+10FFFF.
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    }
    bool valid = len > 0 && i + len <= n && b[i + 1] >= lo && b[i + 1] <= hi;
    for (std::size_t k = 2; valid && k < len; ++k) valid = b[i + k] >= 0x80 && b[i + k] <= 0xBF;
    // C1 controls (U+0080-U+009F, C2 80-9F) act as controls in terminals too.
    if (valid && len == 2 && c == 0xC2 && b[i + 1] <= 0x9F) valid = false;
    if (valid) {
      out.append(value.data() + i, len);
      i += len;
    } else {
      out += kReplacement;
      i += len == 2 && c == 0xC2 && i + 1 < n && b[i + 1] >= 0x80 && b[i + 1] <= 0x9F ? 2 : 1;
    }
  }
  return out;
}

void fail(const std::string& path, const std::string& what) {
  // A name longer than a line is a fault of its own; show its start.
  const std::string name = path.size() > 400 ? quote(path, 80) : path;
  throw Error(name + ": " + what);
}

File File::open(const std::string& path, const char* what) {
  if (path.empty()) throw Error(std::string("no ") + what + " named (an empty file name)");
  if (path.size() > 4000) fail(path, std::string("the ") + what + "'s name is too long");
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) fail(path, std::string("cannot open the ") + what + ": " + std::strerror(errno));
  File f;
  f.fd_ = fd;
  f.path_ = path;
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    fail(path, std::string("is ") + kind_of(st.st_mode) + ", not a regular " + what + " file");
  }
  // Reads from now on may block as reads of a regular file do.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  f.size_ = static_cast<std::uint64_t>(st.st_size);
  return f;
}

File::File(File&& other) noexcept
    : fd_(other.fd_), size_(other.size_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    size_ = other.size_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

File::~File() {
  if (fd_ >= 0) ::close(fd_);
}

std::string File::proc_path() const { return "/proc/self/fd/" + std::to_string(fd_); }

std::size_t File::read_at(std::uint64_t offset, void* dst, std::size_t n) const {
  auto* out = static_cast<char*>(dst);
  std::size_t done = 0;
  while (done < n) {
    const std::size_t chunk = std::min<std::size_t>(n - done, std::size_t{1} << 30);
    const ssize_t got = ::pread(fd_, out + done, chunk, static_cast<off_t>(offset + done));
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(path_, std::string("read failed: ") + std::strerror(errno));
    }
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  return done;
}

void File::read_exact(std::uint64_t offset, void* dst, std::size_t n) const {
  const std::size_t got = read_at(offset, dst, n);
  if (got != n) {
    fail(path_, "ends early: " + std::to_string(n) + " bytes expected at byte " +
                    std::to_string(offset) + ", " + std::to_string(got) + " there");
  }
}

std::string File::read_all(std::uint64_t limit) const {
  if (size_ > limit) {
    fail(path_, "is " + std::to_string(size_) + " bytes, more than the " + std::to_string(limit) +
                    " this kind of file may have");
  }
  std::string out;
  out.resize(static_cast<std::size_t>(size_));
  std::size_t got = read_at(0, out.data(), out.size());
  out.resize(got);
  // The file may have grown since fstat: read on, but never past the limit.
  char probe[65536];
  for (;;) {
    const std::size_t more = read_at(got, probe, sizeof probe);
    if (more == 0) break;
    got += more;
    if (got > limit) {
      fail(path_,
           "is more than the " + std::to_string(limit) + " bytes this kind of file may have");
    }
    out.append(probe, more);
  }
  return out;
}

void check_allocation(const std::string& path, std::uint64_t bytes) {
  // /proc/meminfo through the gate would refuse it (procfs files are regular, size 0), so
  // read it directly; where it cannot be read nothing is refused here.
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return;
  char line[256];
  unsigned long long kib = 0;
  bool found = false;
  while (std::fgets(line, sizeof line, f)) {
    if (std::sscanf(line, "MemAvailable: %llu kB", &kib) == 1) {
      found = true;
      break;
    }
  }
  std::fclose(f);
  if (found && bytes / 1024 > kib) {
    fail(path, "needs " + std::to_string(bytes >> 20) + " MiB for its data, more than the " +
                   std::to_string(kib >> 10) + " MiB of memory available");
  }
}

void check_relative_name(const std::string& header_path, const std::string& name,
                         const char* what) {
  if (name.empty()) fail(header_path, std::string("names an empty ") + what);
  if (name.find('\0') != std::string::npos) {
    fail(header_path, std::string("names a ") + what + " with a NUL byte");
  }
  const fs::path rel(name);
  if (rel.is_absolute()) {
    fail(header_path, std::string(what) + " " + quote(name) +
                          " is an absolute path; it must lie beside the header");
  }
  for (const auto& part : rel) {
    if (part == "..") {
      fail(header_path,
           std::string(what) + " " + quote(name) + " leaves the header's folder ('..')");
    }
  }
}

File open_beside(const std::string& header_path, const std::string& name, const char* what) {
  check_relative_name(header_path, name, what);
  const fs::path rel(name);
  std::error_code ec;
  fs::path folder = fs::path(header_path).parent_path();
  if (folder.empty()) folder = ".";
  const fs::path real_folder = fs::canonical(folder, ec);
  if (ec) fail(header_path, "its folder cannot be resolved: " + ec.message());
  const fs::path real = fs::canonical(folder / rel, ec);
  if (ec)
    fail(header_path, std::string(what) + " " + quote(name) + " cannot be opened: " + ec.message());
  // Links resolved, the file must still be under the header's folder.
  const std::string root = real_folder.string() == "/" ? "/" : real_folder.string() + "/";
  if (!starts_with(real.string(), root)) {
    fail(header_path, std::string(what) + " " + quote(name) + " resolves to " +
                          quote(real.string()) + ", outside the header's folder");
  }
  File f = File::open(real.string(), what);
  // The file opened is the one checked: its descriptor's own path lies in the folder too (a
  // link swapped in between the check and the open is caught here).
  char opened[4096];
  const ssize_t len = ::readlink(f.proc_path().c_str(), opened, sizeof opened - 1);
  if (len <= 0 || !starts_with(std::string(opened, static_cast<std::size_t>(len)), root)) {
    fail(header_path, std::string(what) + " " + quote(name) + " changed while it was opened");
  }
  // A header naming itself would have its own text read as voxels.
  struct stat header {};
  struct stat data {};
  if (::stat(header_path.c_str(), &header) == 0 && ::fstat(f.fd(), &data) == 0 &&
      header.st_dev == data.st_dev && header.st_ino == data.st_ino) {
    fail(header_path, std::string(what) + " " + quote(name) + " is the header itself");
  }
  return f;
}

LinkFolder::LinkFolder() {
  std::string tmpl = (fs::temp_directory_path() / "bsr_io_XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) {
    throw Error(std::string("cannot make a private temporary folder: ") + std::strerror(errno));
  }
  dir_ = tmpl;
}

LinkFolder::~LinkFolder() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string LinkFolder::add(const std::string& name, const File& file) {
  const fs::path p = fs::path(dir_) / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec || ::symlink(file.proc_path().c_str(), p.c_str()) != 0) {
    fail(file.path(), "cannot be handed to the reader (" + p.string() + ")");
  }
  return p.string();
}

std::string read_text_file(const std::string& path, const char* what, std::uint64_t limit) {
  return File::open(path, what).read_all(limit);
}

nlohmann::json parse_json(const std::string& text, const std::string& path, const char* what) {
  using nlohmann::json;
  // Nesting is refused while parsing, before any recursive walk (dump, destruction) of a
  // deep document could overflow the stack.
  const json::parser_callback_t depth_limit = [&](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      fail(path, std::string("the ") + what + " nests deeper than " +
                     std::to_string(kMaxJsonDepth) + " levels");
    }
    return true;
  };
  try {
    return json::parse(text, depth_limit);
  } catch (const json::parse_error& e) {
    const bool at_end = e.byte >= text.size();
    fail(path, std::string("not a valid ") + what + " (" +
                   (at_end ? std::string("the file ends early: truncated?")
                           : "bad JSON at byte " + std::to_string(e.byte)) +
                   ")");
  } catch (const json::exception& e) {
    // Numbers out of range and the like: nlohmann's text without its "[json.exception...]".
    std::string m = e.what();
    if (const auto p = m.find("] "); p != std::string::npos) m = m.substr(p + 2);
    fail(path, std::string("not a valid ") + what + " (" + quote(m, 120) + ")");
  }
}

LineReader::LineReader(const std::string& path, const char* what, std::size_t max_line)
    : file_(File::open(path, what)), max_line_(max_line) {}

bool LineReader::next(std::string& line) {
  for (;;) {
    const auto nl = buffer_.find('\n', start_);
    if (nl != std::string::npos || eof_) {
      if (nl == std::string::npos && start_ >= buffer_.size()) return false;
      const std::size_t end = nl == std::string::npos ? buffer_.size() : nl;
      ++line_;
      if (end - start_ > max_line_) {
        fail(file_.path(), "line " + std::to_string(line_) + " is longer than " +
                               std::to_string(max_line_) + " bytes");
      }
      line.assign(buffer_, start_, end - start_);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      start_ = nl == std::string::npos ? buffer_.size() : nl + 1;
      return true;
    }
    if (buffer_.size() - start_ > max_line_) {
      fail(file_.path(), "line " + std::to_string(line_ + 1) + " is longer than " +
                             std::to_string(max_line_) + " bytes");
    }
    buffer_.erase(0, start_);
    start_ = 0;
    char chunk[65536];
    const std::size_t got = file_.read_at(offset_, chunk, sizeof chunk);
    offset_ += got;
    if (got == 0) eof_ = true;
    buffer_.append(chunk, got);
  }
}

namespace detail {

void rethrow_for(const std::string& path) {
  try {
    throw;
  } catch (const Error& e) {
    const std::string m = e.what();
    if (starts_with(m, path + ":") || starts_with(m, path + " ")) throw;
    fail(path, m);
  } catch (const std::bad_alloc&) {
    fail(path, "not enough memory to read it");
  } catch (const std::exception& e) {
    fail(path, "cannot be read (" + quote(e.what(), 120) + ")");
  }
}

}  // namespace detail

}  // namespace bsr::io
