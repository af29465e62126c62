// What the program told the threading library (bsr/threading.hpp).
#include "bsr/threading.hpp"

#include <cstdlib>
#include <cstring>

namespace bsr {

const char* openmp_wait_policy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* ours = std::getenv("BSR_SET_OMP_WAIT_POLICY");
  if (policy == nullptr) return "the OpenMP runtime's default";
  if (ours != nullptr && std::strcmp(ours, "1") == 0 && std::strcmp(policy, "passive") == 0) {
    return "passive (set by the program's launcher)";
  }
  return policy;
}

}  // namespace bsr
