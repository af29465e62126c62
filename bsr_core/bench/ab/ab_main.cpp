// bsr_core/bench/ab.sh's driver: two variants of bsr_core in one process, their frames (new
// views, recomposites or clip moves) timed in alternating rounds, so that both see the same machine
// (on a shared machine the speed drifts by a third between minutes). Prints the medians and the
// median of the per-round ratios B/A.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace bsr_a {
const char* ab_scene();
void* ab_make(int threads);
void ab_run(void* scene, int mode, int frames, double* out, std::uint64_t* hash);
void ab_free(void* scene);
}  // namespace bsr_a
namespace bsr_b {
const char* ab_scene();
void* ab_make(int threads);
void ab_run(void* scene, int mode, int frames, double* out, std::uint64_t* hash);
void ab_free(void* scene);
}  // namespace bsr_b

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 16;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const char* modes[3] = {"new view", "recomposite", "clip move"};
  const int mode = argc > 3 ? std::atoi(argv[3]) : 0;
  if (mode < 0 || mode > 2) {
    std::fprintf(stderr, "ab: mode must be 0 (new view), 1 (recomposite) or 2 (clip move)\n");
    return 2;
  }
  constexpr int kFrames = 10;
  constexpr int kValues = 5;
  const char* names[kValues] = {"render()", "projection", "splatting", "shading", "compositing"};
  void* a = bsr_a::ab_make(threads);
  void* b = bsr_b::ab_make(threads);
  std::vector<double> va[kValues], vb[kValues], ratio[kValues];
  // Both variants render the same views in the same order, so equal hashes mean frames that
  // are the same bits.
  std::uint64_t ha = 1469598103934665603ull, hb = ha;
  for (int r = 0; r < rounds; ++r) {
    double oa[kValues], ob[kValues];
    if (r % 2 == 0) {
      bsr_a::ab_run(a, mode, kFrames, oa, &ha);
      bsr_b::ab_run(b, mode, kFrames, ob, &hb);
    } else {
      bsr_b::ab_run(b, mode, kFrames, ob, &hb);
      bsr_a::ab_run(a, mode, kFrames, oa, &ha);
    }
    for (int i = 0; i < kValues; ++i) {
      va[i].push_back(oa[i]);
      vb[i].push_back(ob[i]);
      ratio[i].push_back(ob[i] / oa[i]);
    }
  }
  std::printf("%s, %s, %d thread(s), %d rounds of %d frames, ms:\n", modes[mode], bsr_b::ab_scene(),
              threads, rounds, kFrames);
  for (int i = 0; i < kValues; ++i) {
    std::printf("  %-12s A %7.2f  B %7.2f  B/A %.3f\n", names[i], median(va[i]), median(vb[i]),
                median(ratio[i]));
  }
  std::printf("  frames (colour, depth, substance, voxel) of A and B: %s\n",
              ha == hb ? "the same bits" : "DIFFERENT");
  bsr_a::ab_free(a);
  bsr_b::ab_free(b);
  return 0;
}
