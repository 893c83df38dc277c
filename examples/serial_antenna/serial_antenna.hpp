// feeler::AntennaDriver over a serial port (paper II.B antenna): one MOVE per call, replies timed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include <feeler/antenna/driver.hpp>
#include <feeler/antenna/kinematics.hpp>
#include <feeler/core/check.hpp>

#include "protocol.hpp"
#include "serial_port.hpp"

namespace feeler::serial {

/// The device's answer to a VERSION query (the heartbeat).
struct VersionResult {
  bool ok = false;       ///< a well-formed reply with the expected protocol arrived in time
  int protocol = 0;      ///< the device's protocol version (when a reply arrived)
  std::string firmware;  ///< the device's identification text
  std::string message;   ///< when !ok: what went wrong
};

/// Longest reply or move timeout the driver accepts: a day. Longer is a configuration mistake, not
/// a wait a robot should make (the deadline arithmetic saturates anyway: deadline_after).
inline constexpr double kMaxTimeoutS = 86400.0;

class SerialAntenna {
 public:
  struct Settings {
    std::string device_path = {};                ///< e.g. /dev/ttyACM0; required
    int baud = 115200;                           ///< not in the paper: the usual microcontroller USB-serial rate
    double reply_timeout_s = 0.5;                ///< VERSION reply; not in the paper
    double move_timeout_s = 10.0;                ///< MOVE reply: the slowest full move, 1 m; not in the paper
    std::size_t max_line_bytes = kMaxLineBytes;  ///< longer replies are line noise; '\n' included
    double blocked_tolerance_m = 0.005;    ///< a BLOCKED extension may exceed the move's by this; not in the paper
    double contact_tolerance_rad = 0.01;   ///< contact pan/tilt may exceed the joint limits by this; not in the paper
    AntennaKinematics::Settings limits{};  ///< targets outside them are refused, never sent
    int expected_protocol = kProtocolVersion;
  };

  /// Opens the port; throws feeler::InvalidArgument for bad settings, std::runtime_error if it cannot open.
  explicit SerialAntenna(const Settings& s) : s_(validated(s)), limits_(s.limits), port_(s.device_path, s.baud) {}

  const Settings& settings() const { return s_; }

  /// Moves the antenna and waits for the device's verdict; Fault (never a label) on any doubt.
  MoveResult move_to(const JointTarget& target) {
    if (!std::isfinite(target.pan_rad) || !std::isfinite(target.tilt_rad) || !std::isfinite(target.extension_m)) {
      return fault("target is not finite; not sent");
    }
    if (!limits_.within_limits(target)) return fault("target outside the joint limits; not sent");
    const std::uint32_t seq = next_seq();
    const auto start_m = std::exchange(start_extension_m_, std::nullopt);  // unknown until a verdict says
    const auto answer = exchange(format_move(seq, target), seq, s_.move_timeout_s, "MOVE");
    if (const auto* why = std::get_if<std::string>(&answer)) return fault(*why);
    const Reply& r = std::get<Reply>(answer);
    switch (r.kind) {
      case ReplyKind::Reached:
        start_extension_m_ = target.extension_m;
        return MoveResult::reached();
      case ReplyKind::Blocked:
        return contact(target, start_m, r);
      case ReplyKind::Error:
        return fault("device error: " + r.text);
      case ReplyKind::Version:
        break;
    }
    return fault("device answered MOVE " + std::to_string(seq) + " with a VERSION reply");
  }

  /// Heartbeat: asks the device who it is; ok only for a timely reply with the expected protocol.
  VersionResult query_version() {
    VersionResult out;
    const std::uint32_t seq = next_seq();
    const auto answer = exchange(format_version_query(seq), seq, s_.reply_timeout_s, "VERSION");
    if (const auto* why = std::get_if<std::string>(&answer)) {
      out.message = *why;
      return out;
    }
    const Reply& r = std::get<Reply>(answer);
    if (r.kind != ReplyKind::Version) {
      out.message = "device did not answer VERSION " + std::to_string(seq) + " with a VERSION reply";
      return out;
    }
    out.protocol = r.protocol;
    out.firmware = r.text;
    out.ok = r.protocol == s_.expected_protocol;
    if (!out.ok) {
      out.message = "device speaks protocol " + std::to_string(r.protocol) + ", driver expects " +
                    std::to_string(s_.expected_protocol);
    }
    return out;
  }

  /// After the device vanished: opens the port again (throws like the constructor).
  void reopen() {
    port_ = SerialPort(s_.device_path, s_.baud);
    disconnected_.clear();
    start_extension_m_.reset();
  }

  /// Well-formed replies to earlier, timed-out commands that were skipped.
  std::size_t stale_replies_skipped() const { return stale_skipped_; }

 private:
  static Settings validated(const Settings& s) {
    const char* where = "SerialAntenna::Settings";
    FEELER_CHECK(!s.device_path.empty(), where, "device_path is empty");
    FEELER_CHECK(baud_constant(s.baud) != B0, where, "baud is not a standard rate (9600 ... 921600)");
    FEELER_CHECK(s.reply_timeout_s > 0 && s.reply_timeout_s <= kMaxTimeoutS, where,
                 "reply_timeout_s must be in (0, 86400] s (one day)");
    FEELER_CHECK(s.move_timeout_s > 0 && s.move_timeout_s <= kMaxTimeoutS, where,
                 "move_timeout_s must be in (0, 86400] s (one day)");
    FEELER_CHECK(s.max_line_bytes >= 16, where, "max_line_bytes must be >= 16");
    FEELER_CHECK(std::isfinite(s.blocked_tolerance_m) && s.blocked_tolerance_m >= 0, where,
                 "blocked_tolerance_m must be finite and >= 0");
    FEELER_CHECK(std::isfinite(s.contact_tolerance_rad) && s.contact_tolerance_rad >= 0, where,
                 "contact_tolerance_rad must be finite and >= 0");
    return s;
  }

  static MoveResult fault(std::string message) { return MoveResult::fault(std::move(message)); }

  /// A BLOCKED reply's contact pose, checked against the move; Fault when it cannot be where the rod was.
  MoveResult contact(const JointTarget& target, std::optional<double> start_m, const Reply& r) {
    const auto& lim = limits_.settings();
    const double f = r.contact_fraction, tol = s_.contact_tolerance_rad;
    const JointTarget& j = r.contact;
    // The rod's extension runs between the previous pose's and the target's; before a verdict says
    // where the rod is (first move, after a fault) it may be anywhere up to the longest.
    const double longest_m = std::max(target.extension_m, start_m.value_or(lim.extension_max_m));
    const auto pose = " (fraction " + std::to_string(f) + ", pan " + std::to_string(j.pan_rad) + " rad, tilt " +
                      std::to_string(j.tilt_rad) + " rad, extension " + std::to_string(j.extension_m) + " m)";
    if (!(f >= 0 && f <= 1)) return fault("device reported contact outside the move [0, 1]" + pose);
    if (j.extension_m < 0 || j.extension_m > longest_m + s_.blocked_tolerance_m) {
      return fault("device reported BLOCKED at " + std::to_string(j.extension_m) + " m, outside [0, " +
                   std::to_string(longest_m) + " m] (the longer of this move's extensions)" + pose);
    }
    if (j.pan_rad < lim.pan_min_rad - tol || j.pan_rad > lim.pan_max_rad + tol || j.tilt_rad < lim.tilt_min_rad - tol ||
        j.tilt_rad > lim.tilt_max_rad + tol) {
      return fault("device reported contact joints outside the joint limits" + pose);
    }
    start_extension_m_ = j.extension_m;  // the tip stays where it stopped
    return MoveResult::blocked(j.extension_m, f, j);
  }

  std::uint32_t next_seq() {
    seq_ = seq_ == UINT32_MAX ? 1 : seq_ + 1;
    return seq_;
  }

  /// Printable excerpt of what the device sent, for a fault message.
  static std::string quoted(std::string_view bytes) {
    std::string out = "'";
    for (const char c : bytes.substr(0, 40)) {
      if (c >= 0x20 && c <= 0x7e) {
        out += c;
      } else {
        static const char* hex = "0123456789abcdef";
        const auto u = static_cast<unsigned char>(c);
        out += "\\x";
        out += hex[u >> 4];
        out += hex[u & 15];
      }
    }
    return out + (bytes.size() > 40 ? "...'" : "'");
  }

  /// Sends one command and returns the reply carrying its seq, or why there is none.
  std::variant<Reply, std::string> exchange(const std::string& line, std::uint32_t seq, double timeout_s,
                                            const char* what) {
    const std::string name = std::string(what) + ' ' + std::to_string(seq);
    if (!disconnected_.empty()) return "device disconnected earlier (" + disconnected_ + "); call reopen()";
    port_.discard_input();
    const auto deadline = deadline_after(Clock::now(), timeout_s);
    if (auto error = port_.write_all(line, deadline); !error.empty()) {
      if (!port_.write_timed_out()) disconnected_ = error;
      return "cannot send " + name + ": " + error;
    }
    for (;;) {
      const LineRead got = port_.read_line(s_.max_line_bytes, deadline);
      switch (got.status) {
        case LineRead::Status::Timeout:
          if (got.line.empty()) return "no reply to " + name + " within " + std::to_string(timeout_s) + " s";
          return "partial reply " + quoted(got.line) + " to " + name + ": no end of line within " +
                 std::to_string(timeout_s) + " s";
        case LineRead::Status::TooLong:
          return "reply to " + name + " longer than " + std::to_string(s_.max_line_bytes) + " bytes, starting " +
                 quoted(got.line) + " (baud mismatch or not the antenna firmware?)";
        case LineRead::Status::Disconnected:
          disconnected_ = got.message;
          return "device disconnected while waiting for the reply to " + name + ": " + got.message;
        case LineRead::Status::Line:
          break;
      }
      const auto reply = parse_reply(got.line);
      if (!reply) {
        if (const auto why = older_protocol_reply(got.line); !why.empty()) {
          return "protocol mismatch: " + why + ": " + quoted(got.line) + " to " + name + "; update the firmware";
        }
        return "garbage reply " + quoted(got.line) + " to " + name;
      }
      // ERROR 0: the device could not parse our line (noise on the way out): that is the answer.
      if (reply->kind == ReplyKind::Error && reply->seq == 0) return *reply;
      if (reply->seq != seq) {  // a late answer to a command that already timed out
        ++stale_skipped_;
        continue;
      }
      return *reply;
    }
  }

  Settings s_;
  AntennaKinematics limits_;
  SerialPort port_;
  std::uint32_t seq_ = 0;
  std::optional<double> start_extension_m_;  // where the last verdict left the tip, when known
  std::size_t stale_skipped_ = 0;
  std::string disconnected_;  // non-empty once the link is gone: why
};

static_assert(AntennaDriver<SerialAntenna>);

}  // namespace feeler::serial
