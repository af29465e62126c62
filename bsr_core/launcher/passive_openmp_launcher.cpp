// The launcher of a program that runs OpenMP (bsr_passive_openmp in bsr_core/CMakeLists.txt):
// sets OMP_WAIT_POLICY=passive where the user has not set it, then executes the real program
// beside it, BSR_REAL_PROGRAM, with the same arguments. As 3D Slicer's launcher does for its
// environment, and for the same reason: the variable must be in place before the program's
// libraries are initialised, and only a new process guarantees that.
//
// Why passive: a thread that reaches a barrier early then sleeps instead of spinning. The
// viewer always has other threads running (VTK's mappers, llvmpipe, the GUI), and a spinning
// waiter takes the core the thread it waits for needs. Measured on this 2-core machine with
// three busy processes beside it (bsr_core_bench, 256^3 phantom, 512x512, two threads): a clip
// move 40.9 ms spinning (GCC's default) against 21.4 ms passive, a new view 49.8 against 44.5;
// on the quiet machine passive costs 2-8 %.
//
// Why not from inside the program: libgomp reads the variable once, in its initialiser, and
// offers no call to change it. A library initialiser of ours runs too late (bsr-viewer loads
// some 330 libraries; libsoxr needs libgomp, which the loader therefore initialises early), one
// marked -z initfirst too early (before libc's initialiser, which resets the environment), and
// executing the program again from there costs its whole loading a second time (0.25 s).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

int main(int /*argc*/, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    setenv("BSR_SET_OMP_WAIT_POLICY", "1", 1);  // bsr/threading.hpp reports who set it
  }
  // The real program lies beside this one: /proc/self/exe names this launcher's own file.
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "%s: cannot find its own file: %s\n", argv[0], std::strerror(errno));
    return 127;
  }
  self[n] = '\0';
  std::string real(self);
  real.resize(real.rfind('/') + 1);
  real += BSR_REAL_PROGRAM;
  execv(real.c_str(), argv);
  std::fprintf(stderr, "%s: cannot run %s: %s\n", argv[0], real.c_str(), std::strerror(errno));
  return 127;
}
