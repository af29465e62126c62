#include "bsr_io/scene_loader.hpp"

#include <cstdio>
#include <string>
#include <utility>

#include "bsr/error.hpp"
#include "bsr/threshold.hpp"
#include "bsr_io/colour_table.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/volume_loader.hpp"

namespace bsr::io {

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace

LoadedVolume label_by_thresholds(const LoadedVolume& intensity,
                                 const std::vector<double>& thresholds) {
  const Volume& v = intensity.volume;
  if (v.intensity.empty()) throw Error(intensity.path + ": holds no intensities to threshold");
  LoadedVolume out = intensity;
  out.is_label_map = true;
  out.volume.labels.resize(v.intensity.size());
  threshold_labels(v.intensity.data(), v.intensity.size(), thresholds.data(), thresholds.size(),
                   out.volume.labels.data());
  out.segments.clear();
  add_default_segments(out);
  for (auto& s : out.segments) {
    const std::size_t t = s.label - 1u;
    s.name = t + 1 < thresholds.size()
                 ? "intensity " + number(thresholds[t]) + " .. " + number(thresholds[t + 1])
                 : "intensity >= " + number(thresholds[t]);
  }
  return out;
}

LoadedScene load_scene(const SceneFiles& files) {
  if (files.labels.empty() && files.intensity.empty()) {
    throw Error("no volume given: name a label map, an intensity image, or both");
  }
  if (!files.labels.empty() && !files.thresholds.empty()) {
    throw Error(files.labels +
                ": intensity thresholds make substances of an intensity image; a label map has "
                "its own");
  }
  LoadedScene scene;
  LoadedVolume labels;
  if (!files.labels.empty()) {
    ReadOptions o = files.options;
    o.role = Role::Labels;
    labels = load_volume(files.labels, o);
    scene.warnings = labels.warnings;
  }
  Volume volume;
  if (!files.intensity.empty()) {
    ReadOptions o = files.options;
    o.role = Role::Intensity;
    const LoadedVolume intensity = load_volume(files.intensity, o);
    scene.warnings.insert(scene.warnings.end(), intensity.warnings.begin(),
                          intensity.warnings.end());
    if (files.labels.empty()) {
      scene.thresholds = files.thresholds;
      if (scene.thresholds.empty()) {
        const auto& x = intensity.volume.intensity;
        scene.thresholds.push_back(otsu_threshold(x.data(), x.size()));
      }
      labels = label_by_thresholds(intensity, scene.thresholds);
      volume = labels.volume;
    } else {
      volume = pair_volumes(labels, intensity);
    }
  } else {
    volume = labels.volume;
  }
  if (!files.colours.empty()) apply_colour_table(labels, read_colour_table(files.colours));
  add_default_segments(labels);
  scene.space = labels.space;
  scene.segments = labels.segments;
  for (const auto& s : labels.segments) {
    if (s.voxels == 0) continue;  // named in the header but absent: warned by the reader
    Substance sub;
    sub.name = s.name;
    sub.label = s.label;
    sub.colour = s.colour;
    scene.substances.push_back(std::move(sub));
  }
  if (scene.substances.empty()) {
    throw Error((files.labels.empty() ? files.intensity : files.labels) +
                ": no voxel belongs to any substance (all labels are 0)");
  }
  guard_file(files.labels.empty() ? files.intensity : files.labels, [&] { volume.validate(); });
  scene.volume = std::make_shared<const Volume>(std::move(volume));
  return scene;
}

}  // namespace bsr::io
