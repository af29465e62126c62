#pragma once
// The one exception type of the project's libraries. Everything bsr_core (and the layers above
// it) throws derives from bsr::Error, so `main` can catch one type and print one line.
#include <stdexcept>
#include <string>

namespace bsr {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace bsr
