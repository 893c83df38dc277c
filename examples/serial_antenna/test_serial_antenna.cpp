// The serial antenna driver against the reference firmware simulator over a pty pair: every
// reply the device can give, and every way a device can fail, ends in a verdict or a Fault.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <feeler/antenna/executor.hpp>

#include "firmware_simulator.hpp"
#include "protocol.hpp"
#include "serial_antenna.hpp"

using namespace feeler::serial;
using feeler::JointTarget;
using feeler::MoveStatus;

namespace {

constexpr double kTimeout_s = 0.15;  // short, so the silence cases stay fast

struct Rig {
  PtyPair pty = open_pty_pair();
  std::unique_ptr<FirmwareSimulator> device;
  std::unique_ptr<SerialAntenna> driver;

  explicit Rig(FirmwareSimulator::Settings device_settings = {}) {
    device = std::make_unique<FirmwareSimulator>(pty.master_fd, std::move(device_settings));
    driver = std::make_unique<SerialAntenna>(SerialAntenna::Settings{
        .device_path = pty.slave_path, .reply_timeout_s = kTimeout_s, .move_timeout_s = kTimeout_s});
  }
};

const JointTarget kTarget{0.25, -0.125, 0.6};

}  // namespace

TEST_CASE("protocol lines round-trip and reject anything else") {
  const auto move = parse_command(format_move(7, kTarget).substr(0, format_move(7, kTarget).size() - 1));
  REQUIRE(move);
  CHECK(move->kind == Command::Kind::Move);
  CHECK(move->seq == 7);
  CHECK(move->target.pan_rad == doctest::Approx(0.25).epsilon(1e-9));
  CHECK(move->target.tilt_rad == doctest::Approx(-0.125).epsilon(1e-9));
  CHECK(move->target.extension_m == doctest::Approx(0.6).epsilon(1e-9));
  CHECK(format_move(7, kTarget) == "MOVE 7 0.250000 -0.125000 0.600000\n");

  const auto blocked = parse_reply("BLOCKED 12 0.5 0.1 -0.25 0.4125\r");  // CRLF firmware is fine
  REQUIRE(blocked);
  CHECK(blocked->kind == ReplyKind::Blocked);
  CHECK(blocked->seq == 12);
  CHECK(blocked->contact_fraction == 0.5);
  CHECK(blocked->contact.pan_rad == doctest::Approx(0.1));
  CHECK(blocked->contact.tilt_rad == -0.25);
  CHECK(blocked->contact.extension_m == doctest::Approx(0.4125));
  CHECK(format_reply(Reply::blocked(12, 0.5, {0.1, -0.25, 0.4125})) ==
        "BLOCKED 12 0.500000 0.100000 -0.250000 0.412500\n");
  const auto version = parse_reply("VERSION 3 2 antenna-fw 2.1");
  REQUIRE(version);
  CHECK(version->protocol == 2);
  CHECK(version->text == "antenna-fw 2.1");
  const auto error = parse_reply("ERROR 4 tilt motor stalled");
  REQUIRE(error);
  CHECK(error->text == "tilt motor stalled");

  for (const char* bad :
       {"", "REACHED", "REACHED x", "REACHED 1 extra", "reached 1", "REACHED  1", "BLOCKED 1", "BLOCKED 1 0.5 0 0",
        "BLOCKED 1 0.5 0 0 nan", "BLOCKED 1 0.5 0 0 0.4m", "BLOCKED 1 0.5 0 0 0.4 0.1", "BLOCKED 1 0.5  0 0.4",
        "BLOCKED 1 0.5 0 0 0.4 ", "BLOCKED 1 1e-1 0 0 0.4", "ERROR 1", "VERSION 1 x fw", "REACH\x01 1", "REACHED -1",
        "REACHED 99999999999"}) {
    CHECK_MESSAGE(!parse_reply(bad), bad);
    CHECK_MESSAGE(older_protocol_reply(bad).empty(), bad);  // malformed, not merely old
  }
  // A version 1 BLOCKED (the extension only) is never read as a reply, and is named for what it is.
  for (const char* v1 : {"BLOCKED 3 0.412000", "BLOCKED 3 0.4\r"}) {
    CHECK_MESSAGE(!parse_reply(v1), v1);
    CHECK(older_protocol_reply(v1) ==
          "device sent a protocol 1 BLOCKED reply (no contact pose); this driver speaks protocol 2");
  }
  CHECK(!parse_command("MOVE 1 0.1 0.2"));
  CHECK(!parse_command("MOVE 1 0.1 0.2 inf"));
}

TEST_CASE("reached: the device confirms the move and receives exactly the target") {
  Rig rig;
  const auto r = rig.driver->move_to(kTarget);
  CHECK(r.status == MoveStatus::Reached);
  CHECK(r.message.empty());
  const auto got = rig.device->received();
  REQUIRE(got.size() == 1);
  CHECK(got[0].kind == Command::Kind::Move);
  CHECK(got[0].target.pan_rad == doctest::Approx(kTarget.pan_rad).epsilon(1e-9));
  CHECK(got[0].target.tilt_rad == doctest::Approx(kTarget.tilt_rad).epsilon(1e-9));
  CHECK(got[0].target.extension_m == doctest::Approx(kTarget.extension_m).epsilon(1e-9));
}

TEST_CASE("blocked: the model's obstacle stops the tip, and the contact pose comes back") {
  Rig rig({.obstacle_at_m = [](const JointTarget& t) -> std::optional<double> {
    return t.pan_rad > 0 ? std::optional(0.375) : std::nullopt;  // something on the right only
  }});
  // From the retracted start {0, 0, 0.05}, the tip passes 0.375 m after (0.375 - 0.05) / 0.55 of the move.
  const auto right = rig.driver->move_to(kTarget);
  REQUIRE(right.status == MoveStatus::Blocked);
  CHECK(right.blocked_at_extension_m == doctest::Approx(0.375).epsilon(1e-9));
  CHECK(right.contact_fraction == doctest::Approx(0.325 / 0.55).epsilon(0.02));
  REQUIRE(right.contact_joints);
  CHECK(right.contact_joints->pan_rad == doctest::Approx(kTarget.pan_rad * right.contact_fraction).epsilon(1e-5));
  CHECK(right.contact_joints->tilt_rad == doctest::Approx(kTarget.tilt_rad * right.contact_fraction).epsilon(1e-5));
  CHECK(right.contact_joints->extension_m == right.blocked_at_extension_m);
  CHECK(rig.driver->move_to({0.25, 0, 0.3}).status == MoveStatus::Reached);  // retracting: short of the obstacle
  CHECK(rig.driver->move_to({-0.25, 0, 0.3}).status == MoveStatus::Reached);
  CHECK(rig.driver->move_to({-0.25, 0, 0.6}).status == MoveStatus::Reached);  // the left is free
}

TEST_CASE("sweep: a 2 cm pole between two free targets blocks on the way, and the link carries where") {
  // The pole subtends pan (-0.02, 0.02) rad at 0.4 m; at 0.6 m the tips of two poses 1 cm apart differ by
  // under 0.017 rad of pan, so a sweep from one side to the other cannot pass it.
  const FirmwareSimulator::Settings pole{.obstacle_at_m = [](const JointTarget& t) -> std::optional<double> {
    return std::abs(t.pan_rad) < 0.02 ? std::optional(0.4) : std::nullopt;
  }};
  const JointTarget left{-0.25, 0, 0.6}, right{0.25, 0, 0.6};
  for (const JointTarget& alone : {left, right}) {
    Rig rig(pole);  // straight from the retracted start: the rod passes the pole while short
    CHECK(rig.driver->move_to(alone).status == MoveStatus::Reached);
  }
  Rig rig(pole);
  REQUIRE(rig.driver->move_to(left).status == MoveStatus::Reached);
  const auto r = rig.driver->move_to(right);
  REQUIRE(r.status == MoveStatus::Blocked);
  REQUIRE(r.contact_joints);
  CHECK(r.contact_joints->pan_rad > -0.02);
  CHECK(r.contact_joints->pan_rad < -0.02 + 0.6 / std::ceil(0.6 * 0.5 / 0.01));  // within one step of its edge
  CHECK(r.contact_joints->tilt_rad == 0);
  CHECK(r.contact_fraction == doctest::Approx((r.contact_joints->pan_rad - left.pan_rad) / 0.5).epsilon(1e-5));
  CHECK(r.blocked_at_extension_m == doctest::Approx(0.4).epsilon(1e-9));
  CHECK(rig.driver->move_to(left).status == MoveStatus::Reached);  // back the way it came: free again
}

TEST_CASE("a protocol 1 BLOCKED reply is a protocol mismatch, never read as a contact") {
  Rig rig;
  rig.device->script({Step::send("BLOCKED {seq} 0.400000\n")});
  const auto r = rig.driver->move_to(kTarget);
  CHECK(r.status == MoveStatus::Fault);
  CHECK(r.message.find("protocol mismatch: device sent a protocol 1 BLOCKED reply (no contact pose); this "
                       "driver speaks protocol 2") == 0);
  CHECK(r.message.find("'BLOCKED 1 0.400000'") != std::string::npos);
  CHECK(r.message.find("update the firmware") != std::string::npos);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);

  Rig v1({.protocol = 1});  // the heartbeat says so before any move
  const auto v = v1.driver->query_version();
  CHECK_FALSE(v.ok);
  CHECK(v.protocol == 1);
  CHECK(v.message == "device speaks protocol 1, driver expects 2");
}

TEST_CASE("contact poses the move cannot have are faults; ones it can have are taken") {
  Rig rig;
  const JointTarget near{0, 0, 0.3}, far{0, 0, 0.8};
  rig.device->script({
      Step::reached(), Step::blocked(1.5, {0, 0, 0.6}),        // past the target
      Step::blocked(-0.01, {0, 0, 0.3}),                       // before the start
      Step::reached(), Step::blocked(1, {0.25, -0.125, 0.9}),  // beyond the target and the start
      Step::reached(), Step::blocked(0.5, {2.0, 0, 0.3}),      // pan past pi/2 + 0.01
      Step::reached(), Step::blocked(0.5, {0, -1.6, 0.3}),     // tilt past -pi/2 - 0.01
      Step::reached(), Step::blocked(0.5, {0, 0, -0.001}),     // behind the joint
      Step::reached(), Step::blocked(0.25, {1.575, 0, 0.7}),   // retracting: 0.7 m is on the way
  });
  auto expect_fault = [&](const JointTarget& from, const JointTarget& to, const char* why) {
    CAPTURE(why);
    REQUIRE(rig.driver->move_to(from).status == MoveStatus::Reached);
    const auto r = rig.driver->move_to(to);
    CHECK(r.status == MoveStatus::Fault);
    CHECK(r.message.find(why) != std::string::npos);
    CHECK_FALSE(r.contact_joints);
  };
  expect_fault(near, {0, 0, 0.6}, "outside the move [0, 1]");
  const auto negative = rig.driver->move_to(near);  // fraction -0.01
  CHECK(negative.status == MoveStatus::Fault);
  CHECK(negative.message.find("outside the move [0, 1] (fraction -0.010000") != std::string::npos);
  expect_fault(near, kTarget, "BLOCKED at 0.900000 m, outside [0, 0.600000 m]");
  expect_fault(near, kTarget, "outside the joint limits");
  expect_fault(near, kTarget, "outside the joint limits");
  expect_fault(near, kTarget, "BLOCKED at -0.001000 m");
  REQUIRE(rig.driver->move_to(far).status == MoveStatus::Reached);
  const auto back = rig.driver->move_to(near);  // within the tolerances: a real contact
  REQUIRE(back.status == MoveStatus::Blocked);
  CHECK(back.contact_fraction == 0.25);
  CHECK(back.blocked_at_extension_m == 0.7);
  REQUIRE(back.contact_joints);
  CHECK(back.contact_joints->pan_rad == 1.575);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);  // the model answers again
}

TEST_CASE("heartbeat: VERSION names the firmware and checks the protocol") {
  Rig rig({.firmware = "antenna-fw 2.1"});
  const auto v = rig.driver->query_version();
  CHECK(v.ok);
  CHECK(v.protocol == kProtocolVersion);
  CHECK(v.firmware == "antenna-fw 2.1");

  Rig old({.protocol = kProtocolVersion + 1});
  const auto w = old.driver->query_version();
  CHECK_FALSE(w.ok);
  CHECK(w.message.find("protocol") != std::string::npos);
}

TEST_CASE("device ERROR and an impossible BLOCKED are faults that carry the reason") {
  Rig rig;
  rig.device->script({Step::error("pan motor overcurrent"), Step::reached(), Step::blocked(1, {0.25, -0.125, 0.9}),
                      Step::blocked(1, {0.25, -0.125, -0.1}), Step::send("ERROR 0 malformed command\n")});
  const auto e = rig.driver->move_to(kTarget);
  CHECK(e.status == MoveStatus::Fault);
  CHECK(e.message.find("pan motor overcurrent") != std::string::npos);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Fault);  // 0.9 m > 0.6 m, the start and the target
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Fault);  // negative
  const auto unparsed = rig.driver->move_to(kTarget);               // our line reached the device garbled
  CHECK(unparsed.status == MoveStatus::Fault);
  CHECK(unparsed.message.find("malformed command") != std::string::npos);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);  // the link itself is fine
}

TEST_CASE("garbage, wrong-baud noise and an over-long line are faults, and the next move works") {
  Rig rig;
  rig.device->script({Step::send("OK DONE\n"), Step::send("\xf0\x0f\xaa\x55\n"),
                      Step::send(std::string(300, 'R') + "\n"), Step::reached()});
  const auto garbage = rig.driver->move_to(kTarget);
  CHECK(garbage.status == MoveStatus::Fault);
  CHECK(garbage.message.find("garbage") != std::string::npos);
  CHECK(garbage.message.find("OK DONE") != std::string::npos);
  const auto noise = rig.driver->move_to(kTarget);
  CHECK(noise.status == MoveStatus::Fault);
  CHECK(noise.message.find("\\xf0") != std::string::npos);  // shown escaped, never raw
  const auto long_line = rig.driver->move_to(kTarget);
  CHECK(long_line.status == MoveStatus::Fault);
  CHECK(long_line.message.find("longer than") != std::string::npos);  // decided on the length, not a timeout
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
}

TEST_CASE("an over-long line arriving in pieces is dropped up to its end") {
  Rig rig;
  rig.device->script({Step::send(std::string(200, 'x')), Step::send(std::string(200, 'y') + "\n")});
  const auto first = rig.driver->move_to(kTarget);
  CHECK(first.status == MoveStatus::Fault);
  CHECK(first.message.find("longer than") != std::string::npos);
  // The tail of the long line arrives with the next command's exchange and must not be read as a reply.
  const auto second = rig.driver->move_to(kTarget);
  CHECK(second.status == MoveStatus::Fault);
  CHECK(second.message.find("no reply") != std::string::npos);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
}

// No timing assertions: "never a hang" is guarded by the ctest TIMEOUT of this test.
TEST_CASE("silence and a partial line time out as faults") {
  Rig rig;
  rig.device->script({Step::silent(), Step::send("REACHED {seq}"), Step::silent()});
  const auto silent = rig.driver->move_to(kTarget);
  CHECK(silent.status == MoveStatus::Fault);
  CHECK(silent.message.find("no reply") != std::string::npos);

  const auto partial = rig.driver->move_to(kTarget);
  CHECK(partial.status == MoveStatus::Fault);
  CHECK(partial.message.find("partial reply 'REACHED") != std::string::npos);

  const auto v = rig.driver->query_version();
  CHECK_FALSE(v.ok);
  CHECK(v.message.find("no reply") != std::string::npos);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
}

TEST_CASE("a late reply to a timed-out command is skipped, not taken as the answer") {
  Rig rig;
  // Move 1 times out; the device then answers move 2 with its late reply to move 1 first.
  rig.device->script({Step::silent(), Step::send("BLOCKED 1 1.000000 0.25 -0.125 0.2\nREACHED {seq}\n")});
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Fault);
  const auto second = rig.driver->move_to(kTarget);
  CHECK(second.status == MoveStatus::Reached);
  CHECK(rig.driver->stale_replies_skipped() == 1);
}

TEST_CASE("the device vanishing mid-plan: Fault at once, and for every later move") {
  Rig rig;
  rig.device->script({Step::reached(), Step::blocked(1, {0.25, -0.125, 0.3}), Step::vanish()});
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Blocked);
  const auto gone = rig.driver->move_to(kTarget);
  CHECK(gone.status == MoveStatus::Fault);
  CHECK(gone.message.find("disconnected") != std::string::npos);  // the hang-up is seen, not waited out
  for (int i = 0; i < 3; ++i) {
    const auto later = rig.driver->move_to(kTarget);
    CHECK(later.status == MoveStatus::Fault);
    CHECK(later.message.find("disconnected") != std::string::npos);
  }
  CHECK_FALSE(rig.driver->query_version().ok);
}

TEST_CASE("the plan executor over the serial link: a label only from real answers") {
  const std::vector<JointTarget> plan = {{-0.2, -0.1, 0.5}, {0.0, -0.1, 0.5}, {0.2, -0.1, 0.5}, {0.4, -0.1, 0.5}};
  const feeler::PlanExecutor<> executor({.approach_first = false});
  {
    Rig rig;
    const auto probe = executor.execute(*rig.driver, plan);
    CHECK(probe.outcome == feeler::ProbeOutcome::Traversable);
    CHECK(probe.label == feeler::Label::Traversable);
    CHECK(rig.device->received().size() == plan.size());
  }
  {
    Rig rig(
        {.obstacle_at_m = [](const JointTarget& t) { return t.pan_rad > 0.1 ? std::optional(0.3) : std::nullopt; }});
    const auto probe = executor.execute(*rig.driver, plan);
    CHECK(probe.outcome == feeler::ProbeOutcome::NotTraversable);
    CHECK(probe.label == feeler::Label::NotTraversable);
    CHECK(probe.final_step == 2);
    CHECK(probe.trace.back().result.blocked_at_extension_m == doctest::Approx(0.3));
    REQUIRE(probe.trace.back().result.contact_joints);  // on the way from target 1 (pan 0) to target 2
    CHECK(probe.trace.back().result.contact_joints->pan_rad > 0.1);
    CHECK(probe.trace.back().result.contact_fraction > 0.5);  // pan 0.1 is half way; contact just after
    CHECK(probe.trace.back().result.contact_fraction ==
          doctest::Approx(probe.trace.back().result.contact_joints->pan_rad / 0.2).epsilon(1e-5));
  }
  {
    Rig rig;  // the antenna loses power after two targets
    rig.device->script({Step::reached(), Step::reached(), Step::vanish()});
    const auto probe = executor.execute(*rig.driver, plan);
    CHECK(probe.outcome == feeler::ProbeOutcome::Fault);
    CHECK_FALSE(probe.labelled());
    CHECK(probe.trace.size() == 3);
    CHECK(probe.message.find("disconnected") != std::string::npos);
  }
}

TEST_CASE("targets the hardware must not get are refused before anything is sent") {
  Rig rig;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const JointTarget& bad :
       {JointTarget{nan, 0, 0.5}, JointTarget{0, 0, 1.5}, JointTarget{2.0, 0, 0.5}, JointTarget{0, 0, 0.0}}) {
    const auto r = rig.driver->move_to(bad);
    CHECK(r.status == MoveStatus::Fault);
    CHECK(r.message.find("not sent") != std::string::npos);
  }
  CHECK(rig.driver->move_to(kTarget).status == MoveStatus::Reached);
  CHECK(rig.device->received().size() == 1);
}

TEST_CASE("settings are validated, and a missing device is a clear error") {
  using S = SerialAntenna::Settings;
  CHECK_THROWS_AS(SerialAntenna(S{}), feeler::InvalidArgument);
  CHECK_THROWS_AS(SerialAntenna(S{.device_path = "/dev/null", .baud = 12345}), feeler::InvalidArgument);
  CHECK_THROWS_AS(SerialAntenna(S{.device_path = "/dev/null", .reply_timeout_s = 0}), feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(SerialAntenna(S{.device_path = "/nonexistent/ttyACM9"}),
                       doctest::Contains("/nonexistent/ttyACM9"), std::runtime_error);
}

TEST_CASE("number fields beyond 1e6 or not finite are refused, never sent as garbage") {
  // to_chars cannot fit |v| above about 1e24 in the buffer; the line then carried uninitialised bytes.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {1e25, -1e25, 1e300, 1000000.000001, inf, -inf, nan}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(format_move(1, {bad, 0, 0.5}), doctest::Contains("1e6"), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_move(1, {0, bad, 0.5}), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_move(1, {0, 0, bad}), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_reply(Reply::blocked(2, bad, {0, 0, 0.5})), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_reply(Reply::blocked(2, 0.5, {bad, 0, 0.5})), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_reply(Reply::blocked(2, 0.5, {0, bad, 0.5})), feeler::InvalidArgument);
    CHECK_THROWS_AS(format_reply(Reply::blocked(2, 0.5, {0, 0, bad})), feeler::InvalidArgument);
  }
  // At the bound: exact text, within the line limit, and it parses back.
  const std::string line = format_move(3, {1e6, -1e6, 0.5});
  CHECK(line == "MOVE 3 1000000.000000 -1000000.000000 0.500000\n");
  CHECK(line.size() <= kMaxLineBytes);
  const auto back = parse_command(line.substr(0, line.size() - 1));
  REQUIRE(back);
  CHECK(back->target.pan_rad == 1e6);
  CHECK(back->target.tilt_rad == -1e6);
  // The parsers hold to the same bound, so whatever parses formats back.
  CHECK(parse_reply("BLOCKED 1 1000000.000000 -1000000.000000 1000000.000000 1000000.000000"));
  CHECK(!parse_reply("BLOCKED 1 0 0 0 1000000.5"));
  CHECK(!parse_reply("BLOCKED 1 1000000.5 0 0 0.5"));
  // The longest BLOCKED line still fits.
  const std::string longest = format_reply(Reply::blocked(UINT32_MAX, -1e6, {-1e6, -1e6, -1e6}));
  CHECK(longest.size() <= kMaxLineBytes);
  CHECK(parse_reply(longest.substr(0, longest.size() - 1)));
  CHECK(!parse_command("MOVE 1 0 0 -1000000000000000000000000.0"));
}

TEST_CASE("timeouts: at most a day, and deadlines and poll() timeouts saturate") {
  using S = SerialAntenna::Settings;
  const char* path = "/nonexistent/ttyACM9";  // settings are validated before the port is opened
  // 1e10 s overflowed the deadline's nanoseconds (undefined); 30 days wrapped poll()'s int to "forever".
  for (double bad : {1e10, 30 * 86400.0, 86400.5, std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(SerialAntenna(S{.device_path = path, .move_timeout_s = bad}),
                         doctest::Contains("move_timeout_s must be in (0, 86400]"), feeler::InvalidArgument);
    CHECK_THROWS_WITH_AS(SerialAntenna(S{.device_path = path, .reply_timeout_s = bad}),
                         doctest::Contains("reply_timeout_s must be in (0, 86400]"), feeler::InvalidArgument);
  }
  // A day is accepted: the settings pass and the missing device is what fails.
  CHECK_THROWS_AS(
      SerialAntenna(S{.device_path = path, .reply_timeout_s = kMaxTimeoutS, .move_timeout_s = kMaxTimeoutS}),
      std::runtime_error);

  const Clock::time_point now = Clock::now(), max = Clock::time_point::max();
  using std::chrono::milliseconds, std::chrono::seconds;
  for (double huge : {1e10, 1e300, std::numeric_limits<double>::infinity()}) CHECK(deadline_after(now, huge) == max);
  CHECK(deadline_after(now, std::numeric_limits<double>::quiet_NaN()) == now);
  CHECK(deadline_after(now, -1) == now);
  CHECK(deadline_after(now, 0.5) - now == milliseconds(500));
  CHECK(deadline_after(now, 30 * 86400.0) - now == seconds(30 * 86400));

  constexpr int kIntMax = std::numeric_limits<int>::max();
  CHECK(poll_timeout_ms(now, now) == 0);
  CHECK(poll_timeout_ms(now, now - seconds(1)) == 0);
  CHECK(poll_timeout_ms(now, now + std::chrono::nanoseconds(1)) == 1);  // rounded up: never a busy 0
  CHECK(poll_timeout_ms(now, now + milliseconds(1500)) == 1500);
  CHECK(poll_timeout_ms(now, now + milliseconds(kIntMax - 1)) == kIntMax - 1);
  CHECK(poll_timeout_ms(now, now + seconds(30 * 86400)) == kIntMax);  // 2.6e9 ms: clamped, not wrapped
  CHECK(poll_timeout_ms(now, max) == kIntMax);

  // A driver with day-long timeouts still moves at once when the device answers.
  PtyPair pty = open_pty_pair();
  FirmwareSimulator device(pty.master_fd, {});
  SerialAntenna driver(
      S{.device_path = pty.slave_path, .reply_timeout_s = kMaxTimeoutS, .move_timeout_s = kMaxTimeoutS});
  CHECK(driver.move_to(kTarget).status == MoveStatus::Reached);
}

// Its own main: without pseudo-terminals (a chroot without /dev/pts) the tests cannot run at all,
// which is reported as skipped, not failed.
int main(int argc, char** argv) {
  std::string why;
  if (!ptys_available(why)) {
    std::printf("SKIPPED: this system cannot open a pseudo-terminal (%s); the driver tests need one\n", why.c_str());
    return kSkipExitCode;
  }
  doctest::Context context(argc, argv);
  return context.run();
}
