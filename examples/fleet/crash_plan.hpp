// A deterministic crash for the fleet test: `--crash-at POINT:N` makes the robot SIGKILL itself the N-th time it
// reaches POINT (ack: after a local acknowledgement, before its publication; publish: when the broker's PUBACK
// arrives, before the robot records it; merge: after a peer's message arrived, before it is journalled).
#pragma once

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace feeler::fleet {

class CrashPlan {
 public:
  enum class Point { None, Ack, Publish, Merge };

  /// "" for none, else "ack:N", "publish:N" or "merge:N" with N >= 1.
  explicit CrashPlan(const std::string& spec) {
    if (spec.empty()) return;
    const std::size_t colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    point_ = name == "ack"       ? Point::Ack
             : name == "publish" ? Point::Publish
             : name == "merge"   ? Point::Merge
                                 : Point::None;
    std::size_t used = 0;
    try {
      if (colon != std::string::npos) n_ = std::stoull(spec.substr(colon + 1), &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (point_ == Point::None || used == 0 || colon + 1 + used != spec.size() || n_ == 0)
      throw std::invalid_argument("--crash-at wants ack:N, publish:N or merge:N with N >= 1, not '" + spec + "'");
  }
  CrashPlan(const CrashPlan&) = delete;
  CrashPlan& operator=(const CrashPlan&) = delete;

  /// Counts a visit of `p` (from any thread) and dies on the N-th: no cleanup, no flush, as a power-less crash.
  void reached(Point p) {
    if (p == point_ && ++count_ == n_) ::kill(::getpid(), SIGKILL);
  }

 private:
  Point point_ = Point::None;
  std::uint64_t n_ = 0;
  std::atomic<std::uint64_t> count_{0};
};

}  // namespace feeler::fleet
