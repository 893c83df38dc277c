// A raw-mode POSIX serial port with poll()-bounded line I/O: the transport under the antenna driver (paper II.B).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace feeler::serial {

using Clock = std::chrono::steady_clock;

/// now + seconds, saturated at Clock::time_point::max(): casting a duration<double> beyond the
/// clock's range to Clock::duration is undefined (1e10 s overflows nanoseconds). NaN or <= 0: now.
inline Clock::time_point deadline_after(Clock::time_point now, double seconds) {
  if (!(seconds > 0)) return now;
  const double left_s = std::chrono::duration<double>(Clock::time_point::max() - now).count();
  if (seconds >= left_s - 1.0) return Clock::time_point::max();  // 1 s margin for the double's rounding
  return now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// poll()'s timeout for a wait from now until deadline: the milliseconds left, rounded up, clamped
/// to [0, INT_MAX]. A longer wait is polled in INT_MAX chunks; a plain cast of 30 days (2.6e9 ms)
/// would wrap negative, which poll() takes as "wait forever".
inline int poll_timeout_ms(Clock::time_point now, Clock::time_point deadline) {
  constexpr auto kMaxPoll = std::chrono::milliseconds(std::numeric_limits<int>::max());
  if (now >= deadline) return 0;
  const Clock::duration left = deadline - now;  // no overflow: both lie after the clock's epoch
  if (left >= kMaxPoll) return std::numeric_limits<int>::max();
  return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

/// termios speed constant for a baud rate in bits per second; B0 when the rate is not standard.
inline speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

/// Outcome of one line read.
struct LineRead {
  enum class Status { Line, Timeout, TooLong, Disconnected } status = Status::Timeout;
  std::string line;     ///< Line: without '\n'; Timeout: the partial line received so far
  std::string message;  ///< Disconnected: the system's reason
};

class SerialPort {
 public:
  SerialPort() = default;
  /// Opens `path` (a tty) in raw 8N1 mode at `baud`; throws std::runtime_error naming the path.
  SerialPort(const std::string& path, int baud) {
    if (baud_constant(baud) == B0)
      throw std::invalid_argument("SerialPort: unsupported baud rate " + std::to_string(baud));
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("SerialPort: cannot open " + path + ": " + std::strerror(errno));
    termios tio{};
    if (::tcgetattr(fd_, &tio) != 0) fail(path, "tcgetattr");
    ::cfmakeraw(&tio);                  // no echo, no line editing, no CR/LF translation, 8 bits
    tio.c_cflag |= CLOCAL | CREAD;      // ignore modem lines (USB CDC adapters need this)
    tio.c_cflag &= ~(CSTOPB | PARENB);  // 8N1
    tio.c_cc[VMIN] = 0;                 // reads never wait in the kernel: poll() does the waiting
    tio.c_cc[VTIME] = 0;
    if (::cfsetispeed(&tio, baud_constant(baud)) != 0 || ::cfsetospeed(&tio, baud_constant(baud)) != 0) {
      fail(path, "cfsetspeed");
    }
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail(path, "tcsetattr");
    ::tcflush(fd_, TCIOFLUSH);  // whatever the device said before we listened is stale
  }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& o) noexcept
      : fd_(std::exchange(o.fd_, -1)), pending_(std::move(o.pending_)), skip_to_newline_(o.skip_to_newline_) {}
  SerialPort& operator=(SerialPort&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = std::exchange(o.fd_, -1);
      pending_ = std::move(o.pending_);
      skip_to_newline_ = o.skip_to_newline_;
    }
    return *this;
  }
  ~SerialPort() { close(); }

  bool is_open() const { return fd_ >= 0; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  /// Drops input already received, so a new exchange starts clean. Not tcflush(): that could cut
  /// a line in half, and the tail of an over-long line still arriving is dropped up to its end.
  void discard_input() {
    char buf[256];
    for (std::size_t drained = 0; fd_ >= 0 && drained < 65536; drained += sizeof buf) {  // bounded: a babbling device
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) break;
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) break;  // a hang-up is reported by the next read_line
      append_received({buf, static_cast<std::size_t>(n)});
    }
    pending_.clear();
  }

  /// Writes all of `bytes` before `deadline`; empty string on success, else the reason.
  std::string write_all(std::string_view bytes, Clock::time_point deadline) {
    write_timed_out_ = false;
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n > 0) {
        bytes.remove_prefix(static_cast<std::size_t>(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return std::string("write: ") + std::strerror(errno);
      const int waited = wait(POLLOUT, deadline);
      if (waited == 0) {
        write_timed_out_ = true;
        return "write timed out (output buffer full)";
      }
      if (waited < 0) return std::string("write: ") + (errno ? std::strerror(errno) : "device hung up");
    }
    return {};
  }

  /// Whether the last write_all failed by its deadline (the link may still be up) rather than an error.
  bool write_timed_out() const { return write_timed_out_; }

  /// Reads one '\n'-terminated line of at most `max_line_bytes` ('\n' included) before `deadline`.
  LineRead read_line(std::size_t max_line_bytes, Clock::time_point deadline) {
    LineRead out;
    for (;;) {
      if (const auto nl = pending_.find('\n'); nl != std::string::npos) {
        if (nl + 1 > max_line_bytes) return too_long(out);
        out.status = LineRead::Status::Line;
        out.line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        return out;
      }
      if (pending_.size() >= max_line_bytes) return too_long(out);
      const int waited = wait(POLLIN, deadline);
      if (waited == 0) {
        out.status = LineRead::Status::Timeout;
        out.line = pending_;
        return out;
      }
      char buf[256];
      const ssize_t n = waited > 0 ? ::read(fd_, buf, sizeof buf) : -1;
      if (n > 0) {
        append_received({buf, static_cast<std::size_t>(n)});
        continue;
      }
      if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
      // read() == 0 on a tty or EIO: the other end is gone (USB unplugged, pty master closed).
      out.status = LineRead::Status::Disconnected;
      out.message = n == 0 || errno == 0 ? "device hung up" : std::strerror(errno);
      return out;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& path, const char* call) {
    const std::string reason = std::strerror(errno);
    close();
    throw std::runtime_error("SerialPort: " + std::string(call) + " on " + path + ": " + reason);
  }

  void append_received(std::string_view got) {
    if (skip_to_newline_) {
      const auto nl = got.find('\n');
      if (nl == std::string_view::npos) return;
      got.remove_prefix(nl + 1);
      skip_to_newline_ = false;
    }
    pending_.append(got);
  }

  LineRead too_long(LineRead& out) {
    out.status = LineRead::Status::TooLong;
    out.line = pending_.substr(0, 32);  // enough to show the operator what arrived
    // Drop the rest of the over-long line, including bytes still in transit, so the next
    // line read starts at a line boundary.
    const auto nl = pending_.find('\n');
    skip_to_newline_ = nl == std::string::npos;
    pending_.erase(0, nl == std::string::npos ? pending_.size() : nl + 1);
    return out;
  }

  /// poll() for `events` until `deadline`: 1 ready, 0 timed out, -1 error or hang-up (errno set or 0).
  int wait(short events, Clock::time_point deadline) {
    for (;;) {
      pollfd p{fd_, events, 0};
      const int r = ::poll(&p, 1, poll_timeout_ms(Clock::now(), deadline));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return -1;
      if (r == 0) {
        if (Clock::now() >= deadline) return 0;
        continue;  // poll() woke a little early
      }
      if (p.revents & events) return 1;  // data first: a device may answer, then hang up
      errno = 0;
      return -1;  // POLLHUP / POLLERR / POLLNVAL without data
    }
  }

  int fd_ = -1;
  std::string pending_;           // bytes read but not yet returned as a line
  bool skip_to_newline_ = false;  // inside the tail of an over-long line
  bool write_timed_out_ = false;
};

}  // namespace feeler::serial
