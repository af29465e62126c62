// What a picture the application wrote shows, measured, against bounds: for each of N
// equal-width panes side by side (the window's screenshot puts the views so), the fraction of
// lit pixels (any channel above 24 of 255), how many distinct colours they have (5 bits a
// channel), and how far the lit pixels' centroid lies from the pane's centre (as a fraction of
// the pane's diagonal). A black, blank, flat or off-centre pane fails. Prints every figure.
//
//   bsr_png_check FILE [--panes N] [--lit MIN,MAX] [--colours K] [--centred TOL]
//                      [--skip-top PX]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: bsr_png_check FILE [--panes N] [--lit MIN,MAX] [--colours K] "
                 "[--centred TOL] [--skip-top PX]\n");
    return 2;
  }
  int panes = 1, min_colours = 1, skip_top = 0;
  double lit_min = 0.0, lit_max = 1.0, centred = 1.0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--panes") {
      panes = std::atoi(argv[i + 1]);
    } else if (k == "--lit") {
      if (std::sscanf(argv[i + 1], "%lf,%lf", &lit_min, &lit_max) != 2) return 2;
    } else if (k == "--colours") {
      min_colours = std::atoi(argv[i + 1]);
    } else if (k == "--centred") {
      centred = std::atof(argv[i + 1]);
    } else if (k == "--skip-top") {
      skip_top = std::atoi(argv[i + 1]);
    } else {
      std::fprintf(stderr, "bsr_png_check: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  try {
    const bsr::Frame f = bsr::vtk::read_png(argv[1]);
    if (panes < 1 || f.width < panes || skip_top < 0 || skip_top >= f.height) {
      std::fprintf(stderr, "bsr_png_check: %s: %dx%d cannot hold %d panes below %d rows\n", argv[1],
                   f.width, f.height, panes, skip_top);
      return 1;
    }
    bool ok = true;
    const int pane_w = f.width / panes;
    for (int p = 0; p < panes; ++p) {
      std::size_t lit = 0, total = 0;
      double cx = 0.0, cy = 0.0;
      std::set<int> colours;
      for (int y = skip_top; y < f.height; ++y) {
        for (int x = p * pane_w; x < (p + 1) * pane_w; ++x) {
          const unsigned char* c = &f.rgba[4 * (static_cast<std::size_t>(y) * f.width + x)];
          ++total;
          if (c[0] <= 24 && c[1] <= 24 && c[2] <= 24) continue;
          ++lit;
          cx += x - p * pane_w + 0.5;
          cy += y - skip_top + 0.5;
          colours.insert((c[0] >> 3) << 10 | (c[1] >> 3) << 5 | (c[2] >> 3));
        }
      }
      const double fraction = static_cast<double>(lit) / static_cast<double>(total);
      const double h = f.height - skip_top;
      const double n = static_cast<double>(lit);
      const double off =
          lit == 0 ? 1.0
                   : std::hypot(cx / n - 0.5 * pane_w, cy / n - 0.5 * h) / std::hypot(pane_w, h);
      const bool pane_ok = fraction >= lit_min && fraction <= lit_max &&
                           static_cast<int>(colours.size()) >= min_colours && off <= centred;
      std::printf(
          "%s pane %d: lit %.3f (%.3f..%.3f), colours %zu (>= %d), centroid off %.3f "
          "(<= %.3f)%s\n",
          argv[1], p, fraction, lit_min, lit_max, colours.size(), min_colours, off, centred,
          pane_ok ? "" : "  FAIL");
      ok = ok && pane_ok;
    }
    return ok ? 0 : 1;
  } catch (const bsr::Error& e) {
    std::fprintf(stderr, "bsr_png_check: %s\n", e.what());
    return 1;
  }
}
