// Fuzz target: the serial antenna protocol (version 2). Any line either parses or is refused; what parses
// formats back to a line that parses to the same message (numbers to the protocol's 1e-6); a line named as an
// older protocol's reply never parses; formatting arbitrary doubles (a MOVE, a BLOCKED contact pose) either
// gives a printable line within kMaxLineBytes or a clear refusal, never uninitialised bytes.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "serial_antenna/protocol.hpp"

namespace {
using namespace feeler::serial;

bool near(double a, double b) { return std::abs(a - b) <= 1e-6 * (1 + std::abs(a)); }

// A formatted line without its '\n'. The parsers take lines of any length (the port's reader enforces
// kMaxLineBytes), so only a line formatted from numbers alone must fit it.
std::string_view body(const std::string& line, bool must_fit = false) {
  if (line.empty() || line.back() != '\n' || (must_fit && line.size() > kMaxLineBytes)) std::abort();
  return std::string_view(line).substr(0, line.size() - 1);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  if (!older_protocol_reply(line).empty() && parse_reply(line)) std::abort();  // an old reply is never misread
  try {
    if (const auto r = parse_reply(line)) {
      const std::string again = format_reply(*r);
      const auto back = parse_reply(body(again));
      if (!back || back->kind != r->kind || back->seq != r->seq) std::abort();
      if (r->kind == ReplyKind::Blocked &&
          (!near(back->contact_fraction, r->contact_fraction) || !near(back->contact.pan_rad, r->contact.pan_rad) ||
           !near(back->contact.tilt_rad, r->contact.tilt_rad) ||
           !near(back->contact.extension_m, r->contact.extension_m)))
        std::abort();
    }
  } catch (const feeler::InvalidArgument&) {  // a parsed value the formatter refuses: a clear error
  }
  try {
    if (const auto c = parse_command(line); c && c->kind == Command::Kind::Move) {
      const auto back = parse_command(body(format_move(c->seq, c->target)));
      if (!back || back->seq != c->seq || !near(back->target.pan_rad, c->target.pan_rad) ||
          !near(back->target.tilt_rad, c->target.tilt_rad) || !near(back->target.extension_m, c->target.extension_m))
        std::abort();
    }
  } catch (const feeler::InvalidArgument&) {
  }
  if (size >= 4 * sizeof(double)) {  // raw doubles, NaN and 1e300 included
    double v[4];
    std::memcpy(v, data, sizeof v);
    try {
      const std::string out = format_move(7, {v[0], v[1], v[2]});
      for (char ch : body(out, true))
        if (ch < 0x20 || ch > 0x7e) std::abort();
      if (!parse_command(body(out))) std::abort();
    } catch (const feeler::InvalidArgument&) {
    }
    try {
      const std::string out = format_reply(Reply::blocked(UINT32_MAX, v[0], {v[1], v[2], v[3]}));
      for (char ch : body(out, true))
        if (ch < 0x20 || ch > 0x7e) std::abort();
      if (!parse_reply(body(out)) || !older_protocol_reply(body(out)).empty()) std::abort();
    } catch (const feeler::InvalidArgument&) {
    }
  }
  return 0;
}
