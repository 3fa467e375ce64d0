// tests/mavlink/test_mavlink_node.cpp: act::mavlink against node-mavlink, an implementation
// act did not write (tests/mavlink/node, pinned in package-lock.json; installed by
// scripts/install-deps.sh). For every known message, seeded random values and the edge fills
// (zeros so the payload truncates, all-max, all-min/negative, NaN floats, full-length strings):
//  (a) golden: node-mavlink and act encode the same message with the same seq/sysid/compid;
//      the frames must be equal byte for byte. One documented difference: for an all-zero
//      payload node-mavlink 2.3.0 truncates to len 0, while the spec (and act) keep the first
//      byte (len 1); such cases must differ exactly so, and both frames must parse on both sides;
//  (b) node-mavlink's frames, parsed and decoded by act, give the original fields bit for bit;
//  (c) act's frames (truncated payloads included), parsed and decoded by node-mavlink, give the
//      original fields;
//  (d) every constant of enums.hpp (MAV_CMD, MAV_RESULT, ..., MAV_COMPONENT) and ArduCopter's
//      mode numbers (modes.hpp) have the values node-mavlink's generated enums give under the
//      same name (PX4's custom modes are not in the XML: test_mavlink_codec checks them).
// Without node or the npm package the test FAILS (CI must not skip it) and says what to run.
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "act/mavlink/mavlink.hpp"
#include "check.hpp"
#include "mavlink_test_util.hpp"

using namespace act::mavlink;

namespace {

struct Case {
  std::uint32_t msg_id;
  std::string name;
  FrameHeader header;
  std::string fields;               // format_fields()
  std::vector<std::uint8_t> frame;  // act's frame
  bool all_zero;                    // payload all zero (the len 0 / len 1 difference)
};

std::string hex(const std::vector<std::uint8_t>& b) {
  std::string s;
  char h[3];
  for (std::uint8_t x : b) {
    std::snprintf(h, sizeof h, "%02x", x);
    s += h;
  }
  return s;
}
std::vector<std::uint8_t> unhex(const std::string& s) {
  std::vector<std::uint8_t> b;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2)
    b.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return b;
}

std::string node_command() {
  if (std::system("command -v node >/dev/null 2>&1") == 0) return "node";
  if (std::system("command -v nodejs >/dev/null 2>&1") == 0) return "nodejs";
  return {};
}

// Decodes frame as the message named name and compares it with the fields text.
template <class F>
bool with_message(std::uint32_t id, F&& f) {
  bool found = false;
  test::for_each_message([&](auto proto) {
    using M = decltype(proto);
    if (M::msg_id == id) {
      found = true;
      f(proto);
    }
  });
  return found;
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return u;
}

struct Constant {
  std::string enum_name, key;
  long long value;
};

// Every case of an enum class (the values to_string names), as node-mavlink would name it.
template <class E>
void add_enum(std::vector<Constant>& out, const char* node_name, long long max) {
  for (long long v = 0; v <= max; ++v) {
    const std::string_view name = to_string(static_cast<E>(v));
    if (name != "unknown") out.push_back({node_name, upper(name), v});
  }
}

std::vector<Constant> act_constants() {
  std::vector<Constant> c;
  add_enum<MavCmd>(c, "MavCmd", 65535);
  add_enum<MavResult>(c, "MavResult", 255);
  add_enum<MavFrame>(c, "MavFrame", 255);
  add_enum<MavType>(c, "MavType", 255);
  add_enum<MavAutopilot>(c, "MavAutopilot", 255);
  add_enum<MavState>(c, "MavState", 255);
  add_enum<MavLandedState>(c, "MavLandedState", 255);
  add_enum<MavVtolState>(c, "MavVtolState", 255);
  add_enum<MavSeverity>(c, "MavSeverity", 255);
  add_enum<ardupilot::CopterMode>(c, "CopterMode", 255);  // ardupilotmega.xml COPTER_MODE
  for (Constant& k : c)
    if (k.enum_name == "CopterMode" && k.key == "AUTOMATIC") k.key = "AUTO";  // "auto" is a C++ keyword
#define ACT_CONST(E, ns, name) c.push_back({E, upper(#name), static_cast<long long>(ns::name)})
  ACT_CONST("MavModeFlag", mav_mode_flag, custom_mode_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, test_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, auto_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, guided_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, stabilize_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, hil_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, manual_input_enabled);
  ACT_CONST("MavModeFlag", mav_mode_flag, safety_armed);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, x_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, y_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, z_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, vx_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, vy_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, vz_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, ax_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, ay_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, az_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, force_set);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, yaw_ignore);
  ACT_CONST("PositionTargetTypemask", position_target_typemask, yaw_rate_ignore);
#define ACT_GIMBAL_FLAGS(E, ns)                                                                              \
  ACT_CONST(E, ns, retract);                                                                                 \
  ACT_CONST(E, ns, neutral);                                                                                 \
  ACT_CONST(E, ns, roll_lock);                                                                               \
  ACT_CONST(E, ns, pitch_lock);                                                                              \
  ACT_CONST(E, ns, yaw_lock);                                                                                \
  ACT_CONST(E, ns, yaw_in_vehicle_frame);                                                                    \
  ACT_CONST(E, ns, yaw_in_earth_frame);                                                                      \
  ACT_CONST(E, ns, accepts_yaw_in_earth_frame);                                                              \
  ACT_CONST(E, ns, rc_exclusive);                                                                            \
  ACT_CONST(E, ns, rc_mixed)
  ACT_GIMBAL_FLAGS("GimbalManagerFlags", gimbal_manager_flags);
  ACT_GIMBAL_FLAGS("GimbalDeviceFlags", gimbal_device_flags);
#undef ACT_GIMBAL_FLAGS
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, at_roll_limit);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, at_pitch_limit);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, at_yaw_limit);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, encoder_error);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, power_error);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, motor_error);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, software_error);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, comms_error);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, calibration_running);
  ACT_CONST("GimbalDeviceErrorFlags", gimbal_device_error_flags, no_manager);
  ACT_CONST("MavComponent", mav_component, all);
  ACT_CONST("MavComponent", mav_component, autopilot1);
  ACT_CONST("MavComponent", mav_component, camera);
  ACT_CONST("MavComponent", mav_component, gimbal);
  ACT_CONST("MavComponent", mav_component, onboard_computer);
#undef ACT_CONST
  return c;
}

}  // namespace

int main() {
  const std::string dir = ACT_MAVLINK_NODE_DIR;
  const std::string work = ACT_MAVLINK_WORK_DIR;
  const std::string node = node_command();
  if (node.empty() || !std::ifstream(dir + "/node_modules/node-mavlink/package.json")) {
    std::fprintf(stderr,
                 "FAIL: %s. This test checks act::mavlink against node-mavlink and must not be skipped: "
                 "run scripts/install-deps.sh (installs Debian's nodejs/npm and runs npm ci in %s).\n",
                 node.empty() ? "node (nodejs) is not installed" : "node-mavlink is not installed", dir.c_str());
    ACT_CHECK(!"node and node-mavlink are installed");
    return act::test::finish();
  }

  // ---- the cases: per message, every edge fill once and 40 seeded random ones
  std::mt19937_64 rng(0x4D41564C);
  std::vector<Case> cases;
  test::for_each_message([&](auto proto) {
    using M = decltype(proto);
    for (int k = 0; k < 46; ++k) {
      M m{};
      test::fill(m, rng, k < 6 ? test::all_fills[k] : (k % 3 == 0 ? test::Fill::sparse : test::Fill::random));
      Case c;
      c.msg_id = M::msg_id;
      c.name = std::string(M::msg_name);
      c.header = {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(1 + rng() % 255),
                  static_cast<std::uint8_t>(rng())};
      c.fields = test::format_fields(m);
      std::array<std::uint8_t, max_frame_length> buf{};
      const std::size_t n = encode(m, c.header, buf.data(), buf.size());
      c.frame.assign(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      std::uint8_t payload[M::max_length];
      encode_payload(m, payload);
      c.all_zero = true;
      for (std::uint8_t b : payload) c.all_zero = c.all_zero && b == 0;
      cases.push_back(std::move(c));
    }
  });

  {
    std::ofstream out(work + "/node_cases.txt");
    for (const Case& c : cases)
      out << c.name << ' ' << int(c.header.seq) << ' ' << int(c.header.sysid) << ' ' << int(c.header.compid) << ' '
          << c.fields << '\n';
  }
  const std::string enc_cmd = node + " \"" + dir + "/check.js\" encode \"" + work + "/node_cases.txt\" \"" + work +
                              "/node_frames.txt\"";
  ACT_CHECK(std::system(enc_cmd.c_str()) == 0);

  // ---- (a) byte for byte, (b) act parses node's frames
  std::vector<std::vector<std::uint8_t>> node_frames;
  {
    std::ifstream in(work + "/node_frames.txt");
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) node_frames.push_back(unhex(line));
  }
  ACT_CHECK(node_frames.size() == cases.size());
  std::size_t equal = 0, zero_len_difference = 0, decoded_b = 0;
  for (std::size_t i = 0; i < cases.size() && i < node_frames.size(); ++i) {
    const Case& c = cases[i];
    const auto& nf = node_frames[i];
    if (c.all_zero) {
      // node-mavlink: len 0; act: len 1 with the one zero byte; all else equal but the checksum
      const bool as_documented = nf.size() == 12 && c.frame.size() == 13 && nf[1] == 0 && c.frame[1] == 1 &&
                                 std::equal(nf.begin() + 2, nf.begin() + 10, c.frame.begin() + 2) && c.frame[10] == 0;
      if (!as_documented)
        std::fprintf(stderr, "%s zero case: node %s act %s\n", c.name.c_str(), hex(nf).c_str(), hex(c.frame).c_str());
      ACT_CHECK(as_documented);
      ++zero_len_difference;
    } else {
      if (nf != c.frame)
        std::fprintf(stderr, "%s differs:\n  fields %s\n  node %s\n  act  %s\n", c.name.c_str(), c.fields.c_str(),
                     hex(nf).c_str(), hex(c.frame).c_str());
      ACT_CHECK(nf == c.frame);
      equal += nf == c.frame ? 1 : 0;
    }
    Parser p;
    const std::size_t got = p.parse(nf.data(), nf.size(), [&](const Frame& f) {
      ACT_CHECK(f.seq == c.header.seq && f.sysid == c.header.sysid && f.compid == c.header.compid);
      const bool known = with_message(f.msgid, [&](auto proto) {
        using M = decltype(proto);
        M want{}, back{};
        std::istringstream is(c.fields);
        ACT_CHECK(test::parse_fields(is, want));
        ACT_CHECK(decode(f, back));
        const bool same = test::same(want, back);
        if (!same) std::fprintf(stderr, "(b) %s: act decoded %s\n", c.name.c_str(), test::format_fields(back).c_str());
        ACT_CHECK(same);
        decoded_b += same ? 1 : 0;
      });
      ACT_CHECK(known && f.msgid == c.msg_id);
    });
    ACT_CHECK(got == 1);
  }

  // ---- (c) node parses act's frames, one stream of all of them
  {
    std::ofstream out(work + "/act_stream.bin", std::ios::binary);
    for (const Case& c : cases)
      out.write(reinterpret_cast<const char*>(c.frame.data()), static_cast<std::streamsize>(c.frame.size()));
  }
  const std::string dec_cmd = node + " \"" + dir + "/check.js\" decode \"" + work + "/act_stream.bin\" \"" + work +
                              "/node_decoded.txt\"";
  ACT_CHECK(std::system(dec_cmd.c_str()) == 0);
  std::size_t decoded_c = 0, truncated_c = 0, lines = 0;
  {
    std::ifstream in(work + "/node_decoded.txt");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      if (lines >= cases.size()) {
        ++lines;
        break;
      }
      const Case& c = cases[lines++];
      std::istringstream is(line);
      std::string name;
      int seq = -1, sysid = -1, compid = -1, len = -1;
      is >> name >> seq >> sysid >> compid >> len;
      ACT_CHECK(name == c.name && seq == c.header.seq && sysid == c.header.sysid && compid == c.header.compid);
      ACT_CHECK(len == c.frame[1]);
      with_message(c.msg_id, [&](auto proto) {
        using M = decltype(proto);
        M want{}, got{};
        std::istringstream ws(c.fields);
        test::parse_fields(ws, want);
        const bool parsed = test::parse_fields(is, got);
        ACT_CHECK(parsed);
        const bool same = parsed && test::same(want, got);
        if (!same)
          std::fprintf(stderr, "(c) %s: node decoded %s\n  want %s\n", c.name.c_str(), line.c_str(), c.fields.c_str());
        ACT_CHECK(same);
        decoded_c += same ? 1 : 0;
        truncated_c += static_cast<std::size_t>(len) < M::max_length ? 1 : 0;
      });
    }
  }
  ACT_CHECK(lines == cases.size());

  // ---- (d) the constants
  const std::string enum_cmd = node + " \"" + dir + "/check.js\" enums \"" + work + "/node_enums.txt\"";
  ACT_CHECK(std::system(enum_cmd.c_str()) == 0);
  std::vector<Constant> node_constants;
  {
    std::ifstream in(work + "/node_enums.txt");
    Constant k;
    while (in >> k.enum_name >> k.key >> k.value) node_constants.push_back(k);
  }
  std::size_t constants_equal = 0;
  const std::vector<Constant> ours = act_constants();
  for (const Constant& c : ours) {
    bool found = false, equal = false;
    for (const Constant& n : node_constants)
      if (n.enum_name == c.enum_name && n.key == c.key) {
        found = true;
        equal = n.value == c.value;
      }
    if (!equal)
      std::fprintf(stderr, "(d) %s.%s = %lld: node-mavlink %s\n", c.enum_name.c_str(), c.key.c_str(), c.value,
                   found ? "has another value" : "has no such entry");
    ACT_CHECK(equal);
    constants_equal += equal ? 1 : 0;
  }
  std::printf("(d) %zu of %zu constants equal to node-mavlink's\n", constants_equal, ours.size());

  std::printf("%zu cases over %zu messages: (a) %zu frames byte-equal, %zu all-zero cases with the documented len 0/1 "
              "difference; (b) act decoded %zu node frames; (c) node decoded %zu act frames (%zu truncated)\n",
              cases.size(), KnownMessages::size, equal, zero_len_difference, decoded_b, decoded_c, truncated_c);
  ACT_CHECK(decoded_b == cases.size() && decoded_c == cases.size());
  return act::test::finish();
}
