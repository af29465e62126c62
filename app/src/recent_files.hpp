#pragma once
// The recently opened documents, as 3D Slicer's and ITK-SNAP's File > Recent list them: a
// scene (a label map, with its intensity image where one was paired with it) or a session,
// newest first, at most kMax, kept in a JSON file written atomically. No Qt: the window
// builds its menu from entries() and the controller adds what opened.
#include <optional>
#include <string>
#include <vector>

#include "scene_options.hpp"

namespace bsr::app {

struct RecentEntry {
  std::string session;            // a session file; or empty, and then:
  std::string labels, intensity;  // the scene's files (intensity may be empty)
  std::string dicom_series;       // where the intensity is a DICOM folder: which series
  // What the menu shows: the file names (no folders), "labels + intensity" for a pair.
  std::string label() const;
  // The scene to open (the session's is read from its file).
  SceneOptions scene() const;
  bool operator==(const RecentEntry& o) const {
    return session == o.session && labels == o.labels && intensity == o.intensity &&
           dicom_series == o.dicom_series;
  }
};

// An entry for what a window opened: none for the phantom, which is not a file. Paths are
// made absolute, so the entry still opens after the working folder changes.
std::optional<RecentEntry> recent_entry_for(const SceneOptions& scene);
RecentEntry recent_session(const std::string& path);

class RecentFiles {
 public:
  static constexpr int kVersion = 1;
  static constexpr std::size_t kMax = 10;

  // path: the list's file; empty keeps the list in memory only (no user, no file).
  explicit RecentFiles(std::string path);

  // Reads the list. A missing file is an empty list; a file that is not a list of ours throws
  // bsr::Error naming it and what is wrong, and the list stays empty (the caller says so once
  // and goes on: the next add() writes a good one over it).
  void load();
  // Puts `e` first (moving it up if it is listed), drops the oldest past kMax, and writes
  // the file atomically (throws bsr::Error naming it when that fails; the list in memory
  // keeps the entry).
  void add(const RecentEntry& e);
  void clear();
  const std::vector<RecentEntry>& entries() const { return entries_; }
  const std::string& path() const { return path_; }

 private:
  void save() const;
  std::string path_;
  std::vector<RecentEntry> entries_;
};

}  // namespace bsr::app
