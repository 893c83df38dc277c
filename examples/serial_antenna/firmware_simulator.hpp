// Reference firmware side of the antenna line protocol (paper II.B; README.md) on a pty, scriptable to misbehave.
#pragma once

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "protocol.hpp"
#include "serial_port.hpp"

namespace feeler::serial {

/// A pseudo-terminal pair in raw mode: the driver opens `slave_path`, the simulator owns `master_fd`.
struct PtyPair {
  int master_fd = -1;
  std::string slave_path;
};

/// Opens a raw pty pair (throws std::runtime_error). The slave side is closed again: the driver
/// opens it by path, as it would open /dev/ttyACM0, and the line settings stay raw from the start
/// so nothing echoes back before the driver has configured it.
inline PtyPair open_pty_pair() {
  termios raw{};
  ::cfmakeraw(&raw);
  int master = -1, slave = -1;
  char name[128] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) {
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  }
  ::close(slave);  // the pty lives as long as the master is open
  return {master, name};
}

/// Exit code for "cannot run here" (ctest's SKIP_RETURN_CODE): some sandboxes and chroots have
/// no /dev/pts, so no pseudo-terminal can be opened for the simulator.
inline constexpr int kSkipExitCode = 77;

/// Whether this system can open a pseudo-terminal pair; `why` gets the reason when not.
inline bool ptys_available(std::string& why) {
  try {
    const PtyPair pty = open_pty_pair();
    ::close(pty.master_fd);
    return true;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

/// One scripted reaction of the device to the next command it receives.
struct Step {
  enum class Kind {
    Model,   ///< answer as the reference firmware does (obstacle model below)
    Send,    ///< send `text` verbatim, with every "{seq}" replaced by the command's sequence number
    Silent,  ///< say nothing
    Vanish,  ///< close the device side: USB unplugged, power lost
  };
  Kind kind = Kind::Model;
  std::string text;
  double delay_s = 0;  ///< before reacting: a move takes time

  static Step model(double delay_s = 0) { return {Kind::Model, {}, delay_s}; }
  static Step send(std::string text, double delay_s = 0) { return {Kind::Send, std::move(text), delay_s}; }
  static Step reached() { return send("REACHED {seq}\n"); }
  /// BLOCKED with a contact pose, valid or not (the driver's checks are what tests exercise).
  static Step blocked(double fraction, const JointTarget& contact) {
    std::string line = "BLOCKED {seq}";
    for (const double v : {fraction, contact.pan_rad, contact.tilt_rad, contact.extension_m}) {
      line += ' ';
      detail::append_number(line, v);
    }
    return send(line + "\n");
  }
  static Step error(const std::string& reason) { return send("ERROR {seq} " + reason + "\n"); }
  static Step silent() { return {Kind::Silent, {}, 0}; }
  static Step vanish() { return {Kind::Vanish, {}, 0}; }
};

/// Serves the device side of a pty master on its own thread until destroyed.
class FirmwareSimulator {
 public:
  struct Settings {
    std::string firmware = "feeler-antenna-sim/1.0";  ///< identification in the VERSION reply
    int protocol = kProtocolVersion;
    /// The model's world: the extension at which the rod in pose `joints` meets something, or
    /// nullopt when it is free. Default: free space.
    std::function<std::optional<double>(const JointTarget&)> obstacle_at_m = nullptr;
    /// The model checks the rod at poses along the move whose tips lie at most this far apart, as
    /// feeler::sim::SimAntenna does; not in the paper.
    double sweep_spacing_m = 0.01;
    JointTarget start = {0, 0, 0.05};  ///< the joints before the first move: retracted, straight ahead
  };

  explicit FirmwareSimulator(int master_fd) : FirmwareSimulator(master_fd, Settings{}) {}
  FirmwareSimulator(int master_fd, Settings s) : s_(std::move(s)), fd_(master_fd), pose_(s_.start) {
    if (!(s_.sweep_spacing_m >= 1e-4 && std::isfinite(s_.sweep_spacing_m))) {
      throw std::invalid_argument("FirmwareSimulator: sweep_spacing_m must be finite and >= 1e-4");
    }
    if (::pipe(stop_pipe_) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    thread_ = std::thread([this] { serve(); });
  }
  FirmwareSimulator(const FirmwareSimulator&) = delete;
  FirmwareSimulator& operator=(const FirmwareSimulator&) = delete;
  ~FirmwareSimulator() {
    const char stop = 1;
    [[maybe_unused]] const auto n = ::write(stop_pipe_[1], &stop, 1);
    thread_.join();
    if (fd_ >= 0) ::close(fd_);
    ::close(stop_pipe_[0]);
    ::close(stop_pipe_[1]);
  }

  /// Queues reactions for the next commands, in order; once used up, the model answers.
  void script(std::vector<Step> steps) {
    std::lock_guard lock(mutex_);
    for (auto& s : steps) script_.push_back(std::move(s));
  }

  /// Commands received and parsed so far (malformed ones are answered with ERROR, not listed).
  std::vector<Command> received() const {
    std::lock_guard lock(mutex_);
    return received_;
  }

  /// The reference firmware's answer to a command line: what a real microcontroller sends. A move
  /// interpolates the joints linearly from the last pose to the target and stops at the first pose
  /// whose rod meets the obstacle, reporting that pose and how much of the move was made. Called by
  /// the serving thread (it moves the model's rod).
  std::string model_reply(const std::optional<Command>& c) {
    if (!c) return format_reply(Reply::error(0, "malformed command"));
    if (c->kind == Command::Kind::Version) {
      return format_reply(Reply::version(c->seq, s_.protocol, s_.firmware));
    }
    const JointTarget from = pose_, to = c->target;
    const int n = sweep_steps(from, to);
    for (int i = 1; i <= n; ++i) {  // the start pose is where the last move left the rod: free
      const double f = double(i) / n;
      const JointTarget at{from.pan_rad + f * (to.pan_rad - from.pan_rad),
                           from.tilt_rad + f * (to.tilt_rad - from.tilt_rad),
                           from.extension_m + f * (to.extension_m - from.extension_m)};
      const auto hit = s_.obstacle_at_m ? s_.obstacle_at_m(at) : std::nullopt;
      if (hit && *hit < at.extension_m) {
        pose_ = {at.pan_rad, at.tilt_rad, *hit};  // the tip stays against the obstacle
        return format_reply(Reply::blocked(c->seq, f, pose_));
      }
    }
    pose_ = to;
    return format_reply(Reply::reached(c->seq));
  }

 private:
  void serve() {
    std::string pending;
    for (;;) {
      pollfd p[2] = {{fd_, POLLIN, 0}, {stop_pipe_[0], POLLIN, 0}};
      if (::poll(p, 2, -1) < 0) {
        if (errno == EINTR) continue;
        return;
      }
      if (p[1].revents) return;
      char buf[256];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      // EIO: no process has the slave open (before the driver opens it, or after it closed).
      if (n <= 0) {
        if (wait_s(0.005)) return;  // poll reports POLLHUP continuously then: do not spin
        continue;
      }
      pending.append(buf, static_cast<std::size_t>(n));
      for (auto nl = pending.find('\n'); nl != std::string::npos; nl = pending.find('\n')) {
        const std::string line = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        if (!react(line)) return;
      }
      if (pending.size() >= kMaxLineBytes) {  // the firmware's own guard against an endless line
        pending.clear();
        send(format_reply(Reply::error(0, "command line too long")));
      }
    }
  }

  /// Handles one command line; false once the device has vanished.
  bool react(const std::string& line) {
    const auto command = parse_command(line);
    Step step;
    {
      std::lock_guard lock(mutex_);
      if (command) received_.push_back(*command);
      if (!script_.empty()) {
        step = std::move(script_.front());
        script_.pop_front();
      }
    }
    if (step.delay_s > 0 && wait_s(step.delay_s)) return false;
    switch (step.kind) {
      case Step::Kind::Model:
        send(model_reply(command));
        return true;
      case Step::Kind::Send:
        send(substitute_seq(step.text, command ? command->seq : 0));
        return true;
      case Step::Kind::Silent:
        return true;
      case Step::Kind::Vanish:
        ::close(fd_);
        fd_ = -1;
        return false;
    }
    return true;
  }

  static std::string substitute_seq(std::string text, std::uint32_t seq) {
    const std::string tag = "{seq}", value = std::to_string(seq);
    for (auto at = text.find(tag); at != std::string::npos; at = text.find(tag, at + value.size())) {
      text.replace(at, tag.size(), value);
    }
    return text;
  }

  void send(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;  // nobody listening: a real device would not care either
      done += static_cast<std::size_t>(n);
    }
  }

  /// Waits `seconds` unless asked to stop; true when asked to stop.
  bool wait_s(double seconds) {
    // Through the saturating deadline: a plain int cast of seconds * 1000 overflows for long delays.
    const Clock::time_point deadline = deadline_after(Clock::now(), seconds);
    for (;;) {
      pollfd p{stop_pipe_[0], POLLIN, 0};
      const int r = ::poll(&p, 1, poll_timeout_ms(Clock::now(), deadline));
      if (r > 0) return true;
      if ((r < 0 && errno != EINTR) || Clock::now() >= deadline) return false;
    }
  }

  /// Poses along a move so that consecutive tips lie within sweep_spacing_m (as SimAntenna::sweep_steps).
  int sweep_steps(const JointTarget& a, const JointTarget& b) const {
    const double reach = std::max(a.extension_m, b.extension_m);
    const double bound = std::abs(b.extension_m - a.extension_m) +
                         reach * (std::abs(b.pan_rad - a.pan_rad) + std::abs(b.tilt_rad - a.tilt_rad));
    // At most a million poses: a command far outside any antenna's limits must not take forever (or overflow).
    return std::max(1, int(std::ceil(std::min(bound / s_.sweep_spacing_m, 1e6))));
  }

  Settings s_;
  int fd_;
  JointTarget pose_;  // the model's joints; the serving thread's alone
  int stop_pipe_[2] = {-1, -1};
  mutable std::mutex mutex_;
  std::deque<Step> script_;
  std::vector<Command> received_;
  std::thread thread_;
};

}  // namespace feeler::serial
