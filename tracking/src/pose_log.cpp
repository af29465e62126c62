#include "bsr_tracking/pose_log.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"

namespace bsr::tracking {

namespace {

constexpr const char* kHeader = "time_s,prop,tx,ty,tz,qw,qx,qy,qz,status";

[[noreturn]] void bad(const std::string& name, std::size_t line, const std::string& what) {
  throw Error(name + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double number(const std::string& name, std::size_t line, const std::string& text) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    bad(name, line, io::quote(text) + " is not a number");
  }
  if (used != text.size()) bad(name, line, io::quote(text) + " is not a number");
  return x;
}

}  // namespace

std::string format_pose_log(const PoseLog& log) {
  std::ostringstream os;
  os << kHeader << "\n";
  char buf[320];
  for (const auto& r : log.records) {
    const Pose& p = r.pose;
    std::snprintf(buf, sizeof buf, "%.9f,%s,%.9g,%.9g,%.9g,%.12g,%.12g,%.12g,%.12g,%s\n", p.time_s,
                  r.prop.c_str(), p.translation.x, p.translation.y, p.translation.z, p.rotation.w,
                  p.rotation.x, p.rotation.y, p.rotation.z, to_string(p.status));
    os << buf;
  }
  return os.str();
}

namespace {

// One line after another, from memory or from a file: the parse is the same.
template <typename NextLine>
PoseLog parse_lines(const std::string& name, NextLine&& next_line) {
  std::string line;
  std::size_t n = 0;
  if (!next_line(line)) bad(name, 1, "empty pose log");
  ++n;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kHeader) bad(name, 1, std::string("the header is not ") + kHeader);
  PoseLog log;
  double previous = -INFINITY;
  while (next_line(line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    const auto f = split(line);
    if (f.size() != 10) bad(name, n, std::to_string(f.size()) + " fields, expected 10");
    if (f[1].empty()) bad(name, n, "no prop name");
    PoseRecord r;
    r.prop = f[1];
    const double t = number(name, n, f[0]);
    if (!std::isfinite(t)) bad(name, n, "time is not finite");
    if (t < previous) bad(name, n, "time goes back");
    previous = t;
    const glm::dvec3 tr(number(name, n, f[2]), number(name, n, f[3]), number(name, n, f[4]));
    const glm::dquat q(number(name, n, f[5]), number(name, n, f[6]), number(name, n, f[7]),
                       number(name, n, f[8]));
    const std::string& status = f[9];
    if (status == to_string(PoseStatus::Lost) || status == to_string(PoseStatus::Stale)) {
      r.pose.time_s = t;
      r.pose.status = status == "lost" ? PoseStatus::Lost : PoseStatus::Stale;
    } else if (status == to_string(PoseStatus::Valid) ||
               status == to_string(PoseStatus::Repaired) ||
               status == to_string(PoseStatus::Refused)) {
      r.pose = pose_from_parts(tr, q, t);
      if (status == to_string(PoseStatus::Refused)) r.pose.status = PoseStatus::Refused;
    } else {
      bad(name, n, "unknown status " + io::quote(status));
    }
    log.records.push_back(std::move(r));
  }
  return log;
}

}  // namespace

PoseLog parse_pose_log(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  return parse_lines(name, [&](std::string& line) {
    if (!std::getline(in, line)) return false;
    if (line.size() > io::kMaxLineBytes) {
      throw Error(name + ": a line is longer than " + std::to_string(io::kMaxLineBytes) + " bytes");
    }
    return true;
  });
}

PoseLog read_pose_log(const std::string& path) {
  return io::guard_file(path, [&] {
    io::LineReader in(path, "pose log");
    return parse_lines(path, [&](std::string& line) { return in.next(line); });
  });
}

PoseReplay::PoseReplay(PoseLog log, double stale_after_s)
    : log_(std::move(log)), stale_after_s_(stale_after_s) {
  if (!log_.records.empty()) first_time_s_ = log_.records.front().pose.time_s;
}

void PoseReplay::start(double now_s) {
  start_s_ = now_s;
  next_ = 0;
  last_seen_.clear();
}

std::vector<PoseRecord> PoseReplay::poll(double now_s) {
  std::vector<PoseRecord> due;
  const double replay_time = now_s - start_s_;
  while (next_ < log_.records.size() &&
         log_.records[next_].pose.time_s - first_time_s_ <= replay_time) {
    const PoseRecord& r = log_.records[next_++];
    due.push_back(r);
    bool found = false;
    for (auto& [prop, t] : last_seen_) {
      if (prop == r.prop) {
        t = r.pose.time_s - first_time_s_;
        found = true;
      }
    }
    if (!found) last_seen_.emplace_back(r.prop, r.pose.time_s - first_time_s_);
  }
  return due;
}

bool PoseReplay::stale(const std::string& prop, double now_s) const {
  for (const auto& [p, t] : last_seen_) {
    if (p == prop) return (now_s - start_s_) - t > stale_after_s_;
  }
  return true;
}

}  // namespace bsr::tracking
