// act/onboard/link.hpp: a byte link to an autopilot, opened from a URL (POSIX sockets, termios).
//
//   udpin:HOST:PORT      bind HOST:PORT and listen; replies go to the address of the last
//                        datagram received (PX4 SITL's offboard link: udpin:0.0.0.0:14540).
//                        Port 0 binds an ephemeral port (local_port() tells which).
//   udpout:HOST:PORT     send to HOST:PORT; replies are received on the same socket (bound to
//                        an ephemeral local port at open).
//   serial:DEVICE:BAUD   a serial device in raw mode, 8N1, no flow control (hardware or
//                        software), at a standard baud rate: serial:/dev/ttyACM0:921600.
//
// Hosts are IPv4 addresses or names that resolve to one. Set-up (open) throws:
// act::InvalidParameter("url", ...) naming what is wrong with a URL, std::system_error (errno
// text, and the URL) when the OS refuses. send() and receive() never throw and never block
// longer than asked (one thread may receive while another sends): send() is non-blocking (a udpin link that has heard
// from nobody yet returns IoStatus::no_peer; a full socket or serial buffer returns would_block), receive() waits at
// most timeout_ms. A Link is move-only and closes its descriptor when destroyed.
#pragma once

#include <arpa/inet.h>
#include <cerrno>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "act/core/error.hpp"

namespace act::onboard {

enum class LinkKind { udp_in, udp_out, serial };
constexpr std::string_view to_string(LinkKind k) noexcept {
  switch (k) {
    case LinkKind::udp_in: return "udp_in";
    case LinkKind::udp_out: return "udp_out";
    case LinkKind::serial: return "serial";
  }
  return "unknown";
}

/// A parsed link URL.
struct LinkUrl {
  LinkKind kind = LinkKind::udp_in;
  std::string host;        ///< udp: address or name
  std::uint16_t port = 0;  ///< udp
  std::string device;      ///< serial: device path
  std::uint32_t baud = 0;  ///< serial: bits per second
};

namespace detail {

inline bool parse_uint(std::string_view s, std::uint64_t max, std::uint64_t& out) noexcept {
  if (s.empty() || s.size() > 10) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > max) return false;
  out = v;
  return true;
}

/// termios speed constant of a standard baud rate, or B0 when it is not one.
inline speed_t baud_constant(std::uint32_t baud) noexcept {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
#ifdef B460800
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
#endif
    default: return B0;
  }
}

inline constexpr const char* standard_bauds =
    "1200 2400 4800 9600 19200 38400 57600 115200 230400 460800 500000 576000 921600 1000000 1152000 "
    "1500000 2000000 2500000 3000000 3500000 4000000";

}  // namespace detail

/// Parses a link URL; throws act::InvalidParameter("url", reason) naming what is wrong.
inline LinkUrl parse_link_url(std::string_view url) {
  const std::string u(url);
  auto fail = [&](const std::string& why) { throw InvalidParameter("url", "'" + u + "': " + why); };
  const std::size_t colon = url.find(':');
  if (colon == std::string_view::npos)
    fail("expected udpin:HOST:PORT, udpout:HOST:PORT or serial:DEVICE:BAUD");
  const std::string_view scheme = url.substr(0, colon);
  const std::string_view rest = url.substr(colon + 1);
  const std::size_t last = rest.rfind(':');
  LinkUrl out;
  if (scheme == "udpin" || scheme == "udpout") {
    out.kind = scheme == "udpin" ? LinkKind::udp_in : LinkKind::udp_out;
    if (last == std::string_view::npos) fail("missing ':PORT' after the host");
    out.host = std::string(rest.substr(0, last));
    if (out.host.empty()) fail("empty host (use 0.0.0.0 to listen on every interface)");
    std::uint64_t port = 0;
    if (!detail::parse_uint(rest.substr(last + 1), 65535, port)) fail("port must be a number 0..65535");
    if (port == 0 && out.kind == LinkKind::udp_out) fail("udpout needs a port 1..65535 to send to");
    out.port = static_cast<std::uint16_t>(port);
  } else if (scheme == "serial") {
    out.kind = LinkKind::serial;
    if (last == std::string_view::npos) fail("missing ':BAUD' after the device");
    out.device = std::string(rest.substr(0, last));
    if (out.device.empty() || out.device[0] != '/') fail("the device must be an absolute path such as /dev/ttyACM0");
    std::uint64_t baud = 0;
    if (!detail::parse_uint(rest.substr(last + 1), 4000000, baud) ||
        detail::baud_constant(static_cast<std::uint32_t>(baud)) == B0)
      fail("baud rate '" + std::string(rest.substr(last + 1)) + "' is not a standard rate (" + detail::standard_bauds +
           ")");
    out.baud = static_cast<std::uint32_t>(baud);
  } else {
    fail("unknown scheme '" + std::string(scheme) + "' (udpin, udpout or serial)");
  }
  return out;
}

/// What a send or receive did.
enum class IoStatus {
  ok,           ///< bytes moved (IoResult::bytes; 0 from receive() means the wait timed out)
  would_block,  ///< the OS buffer is full (send) or nothing arrived in time (receive)
  no_peer,      ///< udpin: nobody has sent to us yet, so there is no one to reply to
  error,        ///< the OS reported an error (IoResult::error is errno)
};
constexpr std::string_view to_string(IoStatus s) noexcept {
  switch (s) {
    case IoStatus::ok: return "ok";
    case IoStatus::would_block: return "would_block";
    case IoStatus::no_peer: return "no_peer";
    case IoStatus::error: return "error";
  }
  return "unknown";
}

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;
  int error = 0;  ///< errno when status == error
};

class Link {
 public:
  /// Opens the link a URL names (see the top of this header). Throws on a bad URL or OS failure.
  static Link open(std::string_view url) { return Link(parse_link_url(url), std::string(url)); }

  Link(Link&& o) noexcept
      : url_(std::move(o.url_)), spec_(std::move(o.spec_)), fd_(std::exchange(o.fd_, -1)),
        peer_(o.peer_.load(std::memory_order_relaxed)) {}
  Link& operator=(Link&& o) noexcept {
    if (this != &o) {
      close();
      url_ = std::move(o.url_);
      spec_ = std::move(o.spec_);
      fd_ = std::exchange(o.fd_, -1);
      peer_.store(o.peer_.load(std::memory_order_relaxed), std::memory_order_relaxed);
    }
    return *this;
  }
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;
  ~Link() { close(); }

  /// Sends bytes without blocking. A datagram link sends them as one datagram.
  IoResult send(const std::uint8_t* data, std::size_t n) noexcept {
    if (fd_ < 0) return {IoStatus::error, 0, EBADF};
    ssize_t r;
    if (spec_.kind == LinkKind::serial) {
      r = ::write(fd_, data, n);
    } else {
      const std::uint64_t key = peer_.load(std::memory_order_acquire);
      if (key == 0) return {IoStatus::no_peer, 0, 0};
      const sockaddr_in to = address(key);
      r = ::sendto(fd_, data, n, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    if (r >= 0) return {IoStatus::ok, static_cast<std::size_t>(r), 0};
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) return {IoStatus::would_block, 0, errno};
    return {IoStatus::error, 0, errno};
  }

  /// Waits up to timeout_ms for bytes and reads what is there (a datagram link: one datagram,
  /// cut to capacity). Returns ok with bytes == 0 on a time-out. A udpin link remembers the
  /// sender of each datagram as the peer its sends go to.
  IoResult receive(std::uint8_t* buf, std::size_t capacity, int timeout_ms) noexcept {
    if (fd_ < 0) return {IoStatus::error, 0, EBADF};
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready == 0) return {IoStatus::ok, 0, 0};
    if (ready < 0) return errno == EINTR ? IoResult{IoStatus::ok, 0, 0} : IoResult{IoStatus::error, 0, errno};
    ssize_t r;
    if (spec_.kind == LinkKind::serial) {
      r = ::read(fd_, buf, capacity);
      if (r == 0) return {IoStatus::error, 0, EIO};  // the other end went away (a pty's master closed)
    } else {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      r = ::recvfrom(fd_, buf, capacity, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
      if (r >= 0 && spec_.kind == LinkKind::udp_in) peer_.store(key_of(from), std::memory_order_release);
    }
    if (r >= 0) return {IoStatus::ok, static_cast<std::size_t>(r), 0};
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return {IoStatus::ok, 0, 0};
    return {IoStatus::error, 0, errno};
  }

  const std::string& url() const noexcept { return url_; }
  const LinkUrl& spec() const noexcept { return spec_; }
  LinkKind kind() const noexcept { return spec_.kind; }
  /// The descriptor (socket or tty), e.g. for tcgetattr in tests; -1 once closed.
  int fd() const noexcept { return fd_; }
  /// udpin: whether a datagram arrived, so sends have somewhere to go. udpout: always true.
  bool has_peer() const noexcept { return peer_.load(std::memory_order_acquire) != 0; }
  /// The local UDP port (udpin with port 0, udpout); 0 for serial.
  std::uint16_t local_port() const noexcept {
    if (spec_.kind == LinkKind::serial || fd_ < 0) return 0;
    sockaddr_in a{};
    socklen_t len = sizeof a;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
    return ntohs(a.sin_port);
  }
  /// The peer's UDP port (0 when none).
  std::uint16_t peer_port() const noexcept {
    return static_cast<std::uint16_t>(peer_.load(std::memory_order_acquire) & 0xFFFFu);
  }

  void close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  Link(LinkUrl spec, std::string url) : url_(std::move(url)), spec_(std::move(spec)) {
    if (spec_.kind == LinkKind::serial)
      open_serial();
    else
      open_udp();
  }

  [[noreturn]] void os_error(int err, const std::string& what) const {
    throw std::system_error(err, std::generic_category(), url_ + ": " + what);
  }

  sockaddr_in resolve(const std::string& host, std::uint16_t port) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &res);
    if (rc != 0 || res == nullptr)
      throw std::system_error(EHOSTUNREACH, std::generic_category(),
                              url_ + ": cannot resolve host '" + host + "' (" + ::gai_strerror(rc) + ")");
    a.sin_addr = reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr;
    ::freeaddrinfo(res);
    return a;
  }

  void open_udp() {
    const sockaddr_in target = resolve(spec_.host, spec_.port);
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) os_error(errno, "socket");
    if (spec_.kind == LinkKind::udp_in) {
      const int one = 1;
      ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (::bind(fd_, reinterpret_cast<const sockaddr*>(&target), sizeof target) != 0) {
        const int err = errno;
        close();
        os_error(err, "cannot bind " + spec_.host + ":" + std::to_string(spec_.port));
      }
    } else {
      sockaddr_in any{};
      any.sin_family = AF_INET;
      any.sin_addr.s_addr = htonl(INADDR_ANY);
      any.sin_port = 0;
      if (::bind(fd_, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) {
        const int err = errno;
        close();
        os_error(err, "cannot bind a local port");
      }
      peer_.store(key_of(target), std::memory_order_release);
    }
  }

  void open_serial() {
    fd_ = ::open(spec_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) os_error(errno, "cannot open " + spec_.device);
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
      const int err = errno;
      close();
      os_error(err, spec_.device + " is not a terminal (tcgetattr)");
    }
    ::cfmakeraw(&t);                          // no echo, no line discipline, 8 data bits
    t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
    t.c_cflag |= CS8 | CLOCAL | CREAD;        // 8N1, ignore modem lines, enable receiver
    t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);  // no software flow control
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    const speed_t speed = detail::baud_constant(spec_.baud);
    if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 || ::tcsetattr(fd_, TCSANOW, &t) != 0) {
      const int err = errno;
      close();
      os_error(err, "cannot configure " + spec_.device + " (termios, " + std::to_string(spec_.baud) + " baud)");
    }
    ::tcflush(fd_, TCIOFLUSH);
  }

  // The peer as one atomic word (receive() may update it while another thread sends):
  // bit 48 set when there is one, IPv4 address (network order) in bits 16..47, port (host order)
  // in bits 0..15.
  static std::uint64_t key_of(const sockaddr_in& a) noexcept {
    return (std::uint64_t{1} << 48) | (static_cast<std::uint64_t>(a.sin_addr.s_addr) << 16) | ntohs(a.sin_port);
  }
  static sockaddr_in address(std::uint64_t key) noexcept {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = static_cast<in_addr_t>((key >> 16) & 0xFFFFFFFFu);
    a.sin_port = htons(static_cast<std::uint16_t>(key & 0xFFFFu));
    return a;
  }

  std::string url_;
  LinkUrl spec_;
  int fd_ = -1;
  std::atomic<std::uint64_t> peer_{0};
};

}  // namespace act::onboard
