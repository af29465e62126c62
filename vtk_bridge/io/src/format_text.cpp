// The header text helpers every format check shares: case, whole and real numbers, words,
// and the voxel count of a grid.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "internal/vtk_formats.hpp"

namespace bsr::io::detail {

// A whole number of a header, or a failure naming the field: no std::stoll exceptions, no
// silent wrap-around.
long long whole(const std::string& path, const std::string& text, const char* field) {
  // The whole text must be the number: a NUL inside it would end a C string early (MetaIO
  // reads its values as C strings), so the end is compared with the text's own length.
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    fail(path, std::string(field) + " " + quote(text) + " is not a whole number");
  }
  return v;
}

double real(const std::string& path, const std::string& text, const char* field) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    fail(path, std::string(field) + " " + quote(text) + " is not a finite number");
  }
  return v;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::uint64_t checked_count(const std::string& path, const long long d[3],
                            const ReadOptions& options) {
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0) {
      fail(path,
           "dimension " + std::to_string(a) + " is " + std::to_string(d[a]) + ", must be positive");
    }
    if (__builtin_mul_overflow(n, static_cast<std::uint64_t>(d[a]), &n))
      fail(path, "sizes overflow");
  }
  if (n > options.max_voxels) {
    fail(path,
         std::to_string(n) + " voxels is over the limit of " + std::to_string(options.max_voxels));
  }
  return n;
}

}  // namespace bsr::io::detail
