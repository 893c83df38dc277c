// The antenna line protocol (paper II.B antenna; README.md): formatting and strict parsing of every line.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <feeler/antenna/kinematics.hpp>
#include <feeler/core/check.hpp>

namespace feeler::serial {

/// Bumped whenever a line changes meaning; the VERSION reply carries the device's.
/// 2: BLOCKED carries the contact pose along the move (fraction, pan, tilt, extension).
inline constexpr int kProtocolVersion = 2;

/// Longest line either side may send, '\n' included (both sides reject longer ones).
inline constexpr std::size_t kMaxLineBytes = 128;

/// Largest |value| a number field may carry. The fields are joint angles (rad) and extensions (m),
/// so 1e6 is far beyond any antenna; it keeps "-1000000.000000" within the formatting buffer.
inline constexpr double kMaxFieldMagnitude = 1e6;

enum class ReplyKind { Reached, Blocked, Error, Version };

/// One parsed device line.
struct Reply {
  ReplyKind kind = ReplyKind::Error;
  std::uint32_t seq = 0;
  /// Blocked: the share of the move, from the previous pose to the target, made at contact (0..1 when valid).
  double contact_fraction = 0;
  JointTarget contact;  ///< Blocked: the joints at contact; extension_m is where the tip stopped
  int protocol = 0;     ///< Version
  std::string text;     ///< Error: the device's reason; Version: firmware identification

  static Reply reached(std::uint32_t seq) { return with(ReplyKind::Reached, seq); }
  static Reply blocked(std::uint32_t seq, double fraction, const JointTarget& contact) {
    Reply r = with(ReplyKind::Blocked, seq);
    r.contact_fraction = fraction;
    r.contact = contact;
    return r;
  }
  static Reply error(std::uint32_t seq, std::string why) {
    Reply r = with(ReplyKind::Error, seq);
    r.text = std::move(why);
    return r;
  }
  static Reply version(std::uint32_t seq, int protocol, std::string firmware) {
    Reply r = with(ReplyKind::Version, seq);
    r.protocol = protocol;
    r.text = std::move(firmware);
    return r;
  }

 private:
  static Reply with(ReplyKind kind, std::uint32_t seq) {
    Reply r;
    r.kind = kind;
    r.seq = seq;
    return r;
  }
};

/// One parsed host line.
struct Command {
  enum class Kind { Move, Version } kind = Kind::Version;
  std::uint32_t seq = 0;
  JointTarget target;  ///< Move
};

namespace detail {

/// Throws feeler::InvalidArgument for a non-finite value or one above kMaxFieldMagnitude: such a
/// value would not fit the buffer, and a failed to_chars leaves it uninitialised (never send that).
inline void append_number(std::string& out, double v) {
  FEELER_CHECK(std::isfinite(v) && std::abs(v) <= kMaxFieldMagnitude, "serial protocol",
               "a number field must be finite with |value| <= 1e6, got " + std::to_string(v));
  char buf[32];
  // Fixed 6 decimals: micro-radians and micrometres, far below the hardware's resolution.
  // to_chars, not printf: independent of the process locale (no decimal commas).
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  FEELER_CHECK(r.ec == std::errc{}, "serial protocol", "cannot format " + std::to_string(v));
  out.append(buf, r.ptr);
}

inline std::vector<std::string_view> split_spaces(std::string_view line, std::size_t max_fields) {
  std::vector<std::string_view> fields;
  while (!line.empty() && fields.size() + 1 < max_fields) {
    const auto space = line.find(' ');
    fields.push_back(line.substr(0, space));
    if (space == std::string_view::npos) return fields;
    line.remove_prefix(space + 1);
  }
  fields.push_back(line);  // the rest, spaces and all (free text)
  return fields;
}

inline std::optional<std::uint32_t> parse_seq(std::string_view s) {
  std::uint32_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

inline std::optional<double> parse_number(std::string_view s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::fixed);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  if (std::abs(v) > kMaxFieldMagnitude) return std::nullopt;  // as the formatters: whatever parses formats back
  return v;
}

/// Printable ASCII only: anything else is line noise, a baud mismatch or a wrong device.
inline bool printable(std::string_view s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

/// Strips one trailing '\r' so CRLF firmware (Arduino's println) is accepted.
inline std::string_view strip_cr(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

}  // namespace detail

inline std::string format_move(std::uint32_t seq, const JointTarget& t) {
  std::string line = "MOVE " + std::to_string(seq) + ' ';
  detail::append_number(line, t.pan_rad);
  line += ' ';
  detail::append_number(line, t.tilt_rad);
  line += ' ';
  detail::append_number(line, t.extension_m);
  return line + '\n';
}

inline std::string format_version_query(std::uint32_t seq) { return "VERSION " + std::to_string(seq) + '\n'; }

inline std::string format_reply(const Reply& r) {
  std::string line;
  switch (r.kind) {
    case ReplyKind::Reached:
      line = "REACHED " + std::to_string(r.seq);
      break;
    case ReplyKind::Blocked:
      line = "BLOCKED " + std::to_string(r.seq);
      for (const double v : {r.contact_fraction, r.contact.pan_rad, r.contact.tilt_rad, r.contact.extension_m}) {
        line += ' ';
        detail::append_number(line, v);
      }
      break;
    case ReplyKind::Error:
      line = "ERROR " + std::to_string(r.seq) + ' ' + r.text;
      break;
    case ReplyKind::Version:
      line = "VERSION " + std::to_string(r.seq) + ' ' + std::to_string(r.protocol) + ' ' + r.text;
      break;
  }
  return line + '\n';
}

/// A device line without its '\n'; nullopt for anything that is not exactly one of the replies.
/// Numbers are checked for form and the 1e6 bound only: whether a contact pose makes sense for the
/// move (fraction in [0, 1], joints within the limits) is the driver's call, with its own message.
inline std::optional<Reply> parse_reply(std::string_view line) {
  line = detail::strip_cr(line);
  if (!detail::printable(line)) return std::nullopt;
  // BLOCKED has 6 fields; the others end in free text after at most 3 (a 7th field makes the count wrong).
  const auto f = detail::split_spaces(line, line.starts_with("BLOCKED ") ? 7 : 4);
  if (f.size() < 2) return std::nullopt;
  const auto seq = detail::parse_seq(f[1]);
  if (!seq) return std::nullopt;
  Reply r;
  r.seq = *seq;
  if (f[0] == "REACHED" && f.size() == 2) {
    r.kind = ReplyKind::Reached;
    return r;
  }
  if (f[0] == "BLOCKED" && f.size() == 6) {
    const auto fraction = detail::parse_number(f[2]), pan = detail::parse_number(f[3]),
               tilt = detail::parse_number(f[4]), ext = detail::parse_number(f[5]);
    if (!fraction || !pan || !tilt || !ext) return std::nullopt;
    r.kind = ReplyKind::Blocked;
    r.contact_fraction = *fraction;
    r.contact = {*pan, *tilt, *ext};
    return r;
  }
  if (f[0] == "ERROR" && f.size() >= 3) {
    r.kind = ReplyKind::Error;
    r.text = std::string(f[2]) + (f.size() == 4 ? " " + std::string(f[3]) : "");
    return r;
  }
  if (f[0] == "VERSION" && f.size() == 4) {
    const auto p = detail::parse_seq(f[2]);
    if (!p || *p > 1000000) return std::nullopt;
    r.kind = ReplyKind::Version;
    r.protocol = static_cast<int>(*p);
    r.text = std::string(f[3]);
    return r;
  }
  return std::nullopt;
}

/// For a device line parse_reply refuses: why, when it is a well-formed reply of an older protocol
/// version (so the operator hears "update the firmware", not "line noise"); empty otherwise.
inline std::string older_protocol_reply(std::string_view line) {
  line = detail::strip_cr(line);
  if (!detail::printable(line)) return {};
  const auto f = detail::split_spaces(line, 4);
  // Version 1: BLOCKED <seq> <extension_m>. Never read as a v2 reply: it lacks where along the move it hit.
  if (f.size() == 3 && f[0] == "BLOCKED" && detail::parse_seq(f[1]) && detail::parse_number(f[2])) {
    return "device sent a protocol 1 BLOCKED reply (no contact pose); this driver speaks protocol " +
           std::to_string(kProtocolVersion);
  }
  return {};
}

/// A host line without its '\n' (the firmware side's parser); nullopt when malformed.
inline std::optional<Command> parse_command(std::string_view line) {
  line = detail::strip_cr(line);
  if (!detail::printable(line)) return std::nullopt;
  const auto f = detail::split_spaces(line, 6);
  if (f.size() < 2) return std::nullopt;
  const auto seq = detail::parse_seq(f[1]);
  if (!seq) return std::nullopt;
  Command c;
  c.seq = *seq;
  if (f[0] == "VERSION" && f.size() == 2) {
    c.kind = Command::Kind::Version;
    return c;
  }
  if (f[0] == "MOVE" && f.size() == 5) {
    const auto pan = detail::parse_number(f[2]), tilt = detail::parse_number(f[3]), ext = detail::parse_number(f[4]);
    if (!pan || !tilt || !ext) return std::nullopt;
    c.kind = Command::Kind::Move;
    c.target = {*pan, *tilt, *ext};
    return c;
  }
  return std::nullopt;
}

}  // namespace feeler::serial
