// tests/onboard/test_link.cpp: act::onboard::Link. URL parsing and its errors (each naming what
// is wrong), OS errors naming the device and errno text, a udpin link with no peer, UDP over
// 127.0.0.1 both ways (udpin replies to whoever sent last), and a serial link through a
// pseudo-terminal pair with the real termios set-up (raw, 8N1, no flow control, the baud rate).
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>
#include <system_error>
#include <thread>

#include "act/onboard/link.hpp"
#include "check.hpp"

using namespace act::onboard;

namespace {

// Receives until n bytes arrived or ~2 s passed.
std::string receive_text(Link& l, std::size_t n) {
  std::string got;
  std::array<std::uint8_t, 512> buf{};
  for (int i = 0; i < 200 && got.size() < n; ++i) {
    const IoResult r = l.receive(buf.data(), buf.size(), 10);
    if (r.status == IoStatus::ok) got.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
  }
  return got;
}

IoResult send_text(Link& l, const std::string& s) {
  return l.send(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

}  // namespace

int main() {
  // ---- URLs
  {
    const LinkUrl a = parse_link_url("udpin:0.0.0.0:14540");
    ACT_CHECK(a.kind == LinkKind::udp_in && a.host == "0.0.0.0" && a.port == 14540);
    const LinkUrl b = parse_link_url("udpout:127.0.0.1:14550");
    ACT_CHECK(b.kind == LinkKind::udp_out && b.host == "127.0.0.1" && b.port == 14550);
    const LinkUrl c = parse_link_url("serial:/dev/ttyACM0:921600");
    ACT_CHECK(c.kind == LinkKind::serial && c.device == "/dev/ttyACM0" && c.baud == 921600);
    const LinkUrl d = parse_link_url("serial:/dev/serial/by-id/usb-PX4:57600");
    ACT_CHECK(d.device == "/dev/serial/by-id/usb-PX4" && d.baud == 57600);
    ACT_CHECK(to_string(LinkKind::serial) == "serial" && to_string(IoStatus::no_peer) == "no_peer");

    ACT_CHECK_THROWS(parse_link_url("14540"), act::InvalidParameter, "expected udpin:HOST:PORT");
    ACT_CHECK_THROWS(parse_link_url("tcp:1.2.3.4:5"), act::InvalidParameter, "unknown scheme 'tcp'");
    ACT_CHECK_THROWS(parse_link_url("udpin:14540"), act::InvalidParameter, "missing ':PORT'");
    ACT_CHECK_THROWS(parse_link_url("udpin::14540"), act::InvalidParameter, "empty host");
    ACT_CHECK_THROWS(parse_link_url("udpin:0.0.0.0:70000"), act::InvalidParameter, "port must be a number");
    ACT_CHECK_THROWS(parse_link_url("udpin:0.0.0.0:abc"), act::InvalidParameter, "port must be a number");
    ACT_CHECK_THROWS(parse_link_url("udpout:127.0.0.1:0"), act::InvalidParameter, "udpout needs a port");
    ACT_CHECK_THROWS(parse_link_url("serial:ttyUSB0:57600"), act::InvalidParameter, "absolute path");
    ACT_CHECK_THROWS(parse_link_url("serial:/dev/ttyUSB0"), act::InvalidParameter, "missing ':BAUD'");
    ACT_CHECK_THROWS(parse_link_url("serial:/dev/ttyUSB0:123456"), act::InvalidParameter,
                     "'123456' is not a standard rate");
    ACT_CHECK_THROWS(parse_link_url("serial:/dev/ttyUSB0:fast"), act::InvalidParameter, "not a standard rate");
    ACT_CHECK_THROWS(parse_link_url("udpin:0.0.0.0:70000"), act::InvalidParameter, "url: 'udpin:0.0.0.0:70000'");
  }

  // ---- OS errors name the device / host and carry errno's text
  {
    ACT_CHECK_THROWS(Link::open("serial:/dev/act_no_such_tty:57600"), std::system_error,
                     "serial:/dev/act_no_such_tty:57600: cannot open /dev/act_no_such_tty: No such file or directory");
    ACT_CHECK_THROWS(Link::open("serial:/dev/null:57600"), std::system_error, "/dev/null is not a terminal");
    // 192.0.2.1 (TEST-NET-1) is no address of this machine: bind fails, nothing is sent
    ACT_CHECK_THROWS(Link::open("udpin:192.0.2.1:14540"), std::system_error,
                     "udpin:192.0.2.1:14540: cannot bind 192.0.2.1:14540: Cannot assign requested address");
  }

  // ---- UDP loopback: udpin has no peer until it hears from someone, then replies to it
  {
    Link in = Link::open("udpin:127.0.0.1:0");
    ACT_CHECK(in.kind() == LinkKind::udp_in && in.local_port() != 0 && !in.has_peer());
    ACT_CHECK(send_text(in, "nobody").status == IoStatus::no_peer);
    std::array<std::uint8_t, 64> buf{};
    const IoResult idle = in.receive(buf.data(), buf.size(), 5);
    ACT_CHECK(idle.status == IoStatus::ok && idle.bytes == 0);  // time-out

    Link out = Link::open("udpout:127.0.0.1:" + std::to_string(in.local_port()));
    ACT_CHECK(out.has_peer() && out.local_port() != 0);
    const IoResult s1 = send_text(out, "hello px4");
    ACT_CHECK(s1.status == IoStatus::ok && s1.bytes == 9);
    ACT_CHECK(receive_text(in, 9) == "hello px4");
    ACT_CHECK(in.has_peer() && in.peer_port() == out.local_port());
    ACT_CHECK(send_text(in, "hello offboard").status == IoStatus::ok);
    ACT_CHECK(receive_text(out, 14) == "hello offboard");

    // a second sender: udpin now replies to it, the last one heard
    Link other = Link::open("udpout:localhost:" + std::to_string(in.local_port()));
    ACT_CHECK(send_text(other, "me too").status == IoStatus::ok);
    ACT_CHECK(receive_text(in, 6) == "me too");
    ACT_CHECK(in.peer_port() == other.local_port());
    ACT_CHECK(send_text(in, "to other").status == IoStatus::ok);
    ACT_CHECK(receive_text(other, 8) == "to other");

    Link moved = std::move(in);
    ACT_CHECK(moved.fd() >= 0 && in.fd() == -1 && moved.has_peer());
    moved.close();
    ACT_CHECK(send_text(moved, "x").status == IoStatus::error);
  }

  // ---- serial through a pseudo-terminal pair, with the real termios set-up
  {
    int master = -1, slave = -1;
    char name[128] = {};
    ACT_CHECK(::openpty(&master, &slave, name, nullptr, nullptr) == 0);
    if (master >= 0) {
      Link tty = Link::open(std::string("serial:") + name + ":115200");
      ACT_CHECK(tty.kind() == LinkKind::serial && tty.fd() >= 0 && tty.has_peer() == false);
      termios t{};
      ACT_CHECK(::tcgetattr(tty.fd(), &t) == 0);
      ACT_CHECK(::cfgetispeed(&t) == B115200 && ::cfgetospeed(&t) == B115200);
      ACT_CHECK((t.c_cflag & CSIZE) == CS8 && (t.c_cflag & PARENB) == 0 && (t.c_cflag & CSTOPB) == 0);
      ACT_CHECK((t.c_cflag & CRTSCTS) == 0 && (t.c_cflag & CLOCAL) != 0 && (t.c_cflag & CREAD) != 0);
      ACT_CHECK((t.c_iflag & (IXON | IXOFF | IXANY)) == 0);
      ACT_CHECK((t.c_lflag & (ICANON | ECHO | ISIG)) == 0 && (t.c_oflag & OPOST) == 0);
      ACT_CHECK((t.c_iflag & (ICRNL | INLCR | ISTRIP)) == 0);

      // bytes that a cooked tty would change: CR, LF, XON/XOFF, 0xFD, NUL
      const std::string binary("\x0d\x0a\x11\x13\xfd\x00\xfe\x7f", 8);
      ACT_CHECK(::write(master, binary.data(), binary.size()) == static_cast<ssize_t>(binary.size()));
      ACT_CHECK(receive_text(tty, binary.size()) == binary);
      ACT_CHECK(send_text(tty, binary).status == IoStatus::ok);
      std::string back;
      char c[64];
      for (int i = 0; i < 200 && back.size() < binary.size(); ++i) {
        const ssize_t r = ::read(master, c, sizeof c);
        if (r > 0) back.append(c, static_cast<std::size_t>(r));
        else std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ACT_CHECK(back == binary);
      ::close(master);
      ::close(slave);
    }
  }
  return act::test::finish();
}
