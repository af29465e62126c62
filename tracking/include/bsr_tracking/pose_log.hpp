#pragma once
#include <string>
#include <vector>

#include "bsr_tracking/pose.hpp"

namespace bsr::tracking {

// One line of a pose log: which prop, and its pose at a time.
struct PoseRecord {
  std::string prop;  // "head", "plane", "wand", or any name a binding uses
  Pose pose;
};

// A recorded session of poses, in time order: for tests, demos and bug reports, and the format
// any live source records to. CSV with the header
//   time_s,prop,tx,ty,tz,qw,qx,qy,qz,status
// (mm, unit quaternion, status as to_string writes it).
struct PoseLog {
  std::vector<PoseRecord> records;
};

std::string format_pose_log(const PoseLog& log);

// Throws bsr::Error naming `name` (the file) and the line of anything malformed: a missing
// header, a wrong field count, a number that is not one, an unknown status, a time going back.
// Every pose is checked as a live one would be (pose_from_parts): a refused one is kept with
// status Refused, so a replay shows it refused rather than applying it.
PoseLog parse_pose_log(const std::string& text, const std::string& name);
// A pose log file, read a line at a time through the file gate (bsr_io/file_gate.hpp): a
// regular file, lines of at most 4 KiB, memory with the records, never with a line's claim.
PoseLog read_pose_log(const std::string& path);

// Replays a log at its own timing: poll(now) returns every record whose time, counted from
// the first record, is due by `now` seconds after start(). Props with no update for longer
// than `stale_after_s` are reported stale.
class PoseReplay {
 public:
  explicit PoseReplay(PoseLog log, double stale_after_s = 0.5);
  void start(double now_s);
  std::vector<PoseRecord> poll(double now_s);
  bool finished() const { return next_ >= log_.records.size(); }
  // True when `prop` has had no record for stale_after_s (or none at all) by now_s.
  bool stale(const std::string& prop, double now_s) const;

 private:
  PoseLog log_;
  double stale_after_s_;
  double start_s_ = 0.0;
  double first_time_s_ = 0.0;
  std::size_t next_ = 0;
  std::vector<std::pair<std::string, double>> last_seen_;  // prop, replay time
};

}  // namespace bsr::tracking
