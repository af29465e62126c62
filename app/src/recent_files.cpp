#include "recent_files.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "json_reader.hpp"

namespace bsr::app {

namespace {

using nlohmann::json;

std::string absolute(const std::string& p) {
  if (p.empty()) return p;
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

std::string file_name(const std::string& p) { return std::filesystem::path(p).filename().string(); }

}  // namespace

std::string RecentEntry::label() const {
  if (!session.empty()) return file_name(session) + " (session)";
  if (intensity.empty()) return file_name(labels);
  return file_name(labels) + " + " + file_name(intensity);
}

SceneOptions RecentEntry::scene() const {
  SceneOptions o;
  if (!labels.empty()) o.files = {labels};
  o.intensity = intensity;
  o.dicom_series = dicom_series;
  return o;
}

std::optional<RecentEntry> recent_entry_for(const SceneOptions& scene) {
  if (scene.phantom || scene.files.empty()) return std::nullopt;
  RecentEntry e;
  e.labels = absolute(scene.files[0]);
  e.intensity = absolute(scene.intensity);
  e.dicom_series = scene.dicom_series;
  return e;
}

RecentEntry recent_session(const std::string& path) {
  RecentEntry e;
  e.session = absolute(path);
  return e;
}

RecentFiles::RecentFiles(std::string path) : path_(std::move(path)) {}

void RecentFiles::load() {
  entries_.clear();
  if (path_.empty()) return;
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path_, ec))) return;
  // Through the gate, as every document: a FIFO, a link to a device or a file of gigabytes
  // is refused before a byte is parsed.
  const json j =
      io::parse_json(io::read_text_file(path_, "recent files list"), path_, "recent files list");
  if (!j.is_object() || !j.contains("bsr_viewer_recent")) {
    throw Error(path_ + ": not a bsr-viewer recent files list (no 'bsr_viewer_recent' version)");
  }
  detail::check_version(path_, j["bsr_viewer_recent"], kVersion, "recent files list");
  const detail::JsonReader r{path_};
  const json& list = r.at(j, "recent", "list");
  if (!list.is_array()) throw Error(path_ + ": recent is not a list");
  std::vector<RecentEntry> read;
  for (std::size_t i = 0; i < list.size() && read.size() < kMax; ++i) {
    const std::string where = "recent[" + std::to_string(i) + "]";
    RecentEntry e;
    if (list[i].is_object() && list[i].contains("session")) {
      e.session = r.file_name(list[i], "session", where);
      if (e.session.empty()) throw Error(path_ + ": " + where + ".session is empty");
    } else {
      e.labels = r.file_name(list[i], "labels", where);
      e.intensity = r.file_name(list[i], "intensity", where);
      if (e.labels.empty()) throw Error(path_ + ": " + where + ".labels is empty");
      if (list[i].contains("dicom_series")) {
        e.dicom_series = r.string(list[i], "dicom_series", where);
      }
    }
    if (std::find(read.begin(), read.end(), e) == read.end()) read.push_back(std::move(e));
  }
  entries_ = std::move(read);
}

void RecentFiles::add(const RecentEntry& e) {
  entries_.erase(std::remove(entries_.begin(), entries_.end(), e), entries_.end());
  entries_.insert(entries_.begin(), e);
  if (entries_.size() > kMax) entries_.resize(kMax);
  save();
}

void RecentFiles::clear() {
  entries_.clear();
  save();
}

void RecentFiles::save() const {
  if (path_.empty()) return;
  json list = json::array();
  for (const RecentEntry& e : entries_) {
    if (!e.session.empty()) {
      list.push_back({{"session", detail::file_name_json(e.session)}});
    } else {
      json entry = {{"labels", detail::file_name_json(e.labels)},
                    {"intensity", detail::file_name_json(e.intensity)}};
      if (!e.dicom_series.empty()) entry["dicom_series"] = e.dicom_series;
      list.push_back(entry);
    }
  }
  const json j = {{"bsr_viewer_recent", kVersion}, {"recent", list}};
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::path(path_).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  write_file_atomically(path_, j.dump(2) + "\n");
}

}  // namespace bsr::app
