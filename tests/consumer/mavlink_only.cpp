// Built against an installed act with act::mavlink alone (no Eigen, no threads): encodes a
// HEARTBEAT, parses it back byte by byte and decodes it. Run after the build (POST_BUILD).
#include <act/mavlink/mavlink.hpp>

#include <cstdio>

int main() {
  namespace mav = act::mavlink;
  mav::Encoder enc(1, mav::mav_component::onboard_computer);
  mav::Heartbeat hb;
  hb.custom_mode = mav::px4::custom_mode(mav::px4::MainMode::offboard);
  std::array<std::uint8_t, mav::max_frame_length> buf{};
  const std::size_t n = enc.encode(hb, buf);
  mav::Parser parser;
  mav::Heartbeat back;
  bool ok = false;
  for (std::size_t i = 0; i < n; ++i)
    if (parser.push(buf[i])) ok = mav::decode(parser.frame(), back) && back.custom_mode == hb.custom_mode;
  if (!ok) return 1;
  std::printf("act mavlink consumer ok: %zu-byte HEARTBEAT, mode %s\n", n,
              mav::px4::to_string(mav::px4::main_mode(back.custom_mode)).data());
  return 0;
}
