#include "info_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "bsr_io/colour_table.hpp"
#include "bsr_io/orientation.hpp"
#include "bsr_io/volume_loader.hpp"

namespace bsr::app {

namespace {

struct InfoOptions {
  std::vector<std::string> files;
  bool labels = false;
  bool intensity = false;
  std::string colours;
};

void print(const io::LoadedVolume& v) {
  const Volume& g = v.volume;
  std::printf("%s\n", v.path.c_str());
  std::printf("  format     %s, encoding %s, space %s\n", v.format.c_str(), v.encoding.c_str(),
              v.space.empty() ? "(none)" : v.space.c_str());
  std::printf("  dims       %lld x %lld x %lld\n", static_cast<long long>(g.dims[0]),
              static_cast<long long>(g.dims[1]), static_cast<long long>(g.dims[2]));
  std::printf("  spacing    %g %g %g mm\n", g.spacing.x, g.spacing.y, g.spacing.z);
  std::printf("  origin     %g %g %g mm (LPS)\n", g.origin.x, g.origin.y, g.origin.z);
  for (int r = 0; r < 3; ++r) {
    std::printf("  %s %9.6f %9.6f %9.6f\n", r == 0 ? "direction " : "          ", g.direction[0][r],
                g.direction[1][r], g.direction[2][r]);
  }
  const std::string letters = io::axis_letters(g.direction);
  std::printf("  axes       i->%c j->%c k->%c", letters[0], letters[1], letters[2]);
  if (const double o = io::obliquity_deg(g.direction); o > 1e-3) {
    std::printf(" (oblique, up to %.2f degrees off)", o);
  }
  std::printf("\n");
  // Types outside ScalarType (32-bit integers, doubles) are kept as float32 intensities, or
  // as 16-bit labels.
  const std::string type = v.scalar_type != ScalarType::None ? std::string(to_string(v.scalar_type))
                           : v.disk_type.empty()
                               ? std::string("float32")
                               : v.disk_type + (v.is_label_map ? "" : " (kept as float32)");
  std::printf("  data       %s %s, range %g .. %g\n", type.c_str(),
              v.is_label_map ? "labels" : "intensities", v.min_value, v.max_value);
  for (const auto& s : v.segments) {
    std::printf("  segment    %5u %-20s colour %.2f %.2f %.2f  layer %d  %llu voxels\n",
                static_cast<unsigned>(s.label), s.name.c_str(), s.colour.r, s.colour.g, s.colour.b,
                s.layer, static_cast<unsigned long long>(s.voxels));
  }
}

void run_info(const InfoOptions& o) {
  if (o.labels && o.intensity) throw Error("info: --labels and --intensity exclude each other");
  io::ReadOptions ro;
  ro.role = o.labels ? io::Role::Labels : o.intensity ? io::Role::Intensity : io::Role::Auto;
  std::vector<io::Segment> table;
  if (!o.colours.empty()) table = io::read_colour_table(o.colours);
  for (const auto& f : o.files) {
    io::LoadedVolume v = io::load_volume(f, ro);
    for (const auto& w : v.warnings) std::fprintf(stderr, "bsr-viewer: warning: %s\n", w.c_str());
    if (!table.empty() && v.is_label_map) io::apply_colour_table(v, table);
    print(v);
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print what volume files hold");
  cmd->add_option("files", opts->files,
                  "Volume files (.nrrd, .nhdr, .seg.nrrd, .vtk, .vti, .mha, .mhd, .nii, .nii.gz)")
      ->required();
  cmd->add_flag("--labels", opts->labels, "Read the data as a label map");
  cmd->add_flag("--intensity", opts->intensity, "Read the data as intensities");
  cmd->add_option("--colours", opts->colours,
                  "Names and colours from an ITK-SNAP label file or a 3D Slicer colour table");
  cmd->callback([opts] { run_info(*opts); });
}

}  // namespace bsr::app
