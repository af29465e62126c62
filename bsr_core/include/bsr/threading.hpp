#pragma once

namespace bsr {

// OpenMP's wait policy as the program runs it: "passive (set by the program's launcher)", the
// user's OMP_WAIT_POLICY where one was given, or the runtime's default
// (bsr_core/launcher/passive_openmp_launcher.cpp says why passive).
const char* openmp_wait_policy();

}  // namespace bsr
