// act/mocap/asf.hpp: the Acclaim skeleton file (ASF), as the CMU MoCap database
// writes it: units, root (dof order, rotation axis order, position, orientation),
// bones (direction, length, axis, dof, limits) and the hierarchy.
//
// Lengths stay in the file's units here; metres_per_unit() gives CMU's own
// conversion (mocap.cs.cmu.edu/faqs.php: "multiplied by (1.0/0.45)*2.54/100.0",
// 0.45 being the ASF ":units length" and 2.54/100 inches to metres). See docs/skeleton.md.
#pragma once

#include <act/core/error.hpp>
#include <act/mocap/text_reader.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace act::mocap {

/// One degree of freedom of an ASF bone or of the root.
enum class Dof { TX, TY, TZ, RX, RY, RZ };

inline std::string_view to_string(Dof d) noexcept {
  switch (d) {
    case Dof::TX: return "tx";
    case Dof::TY: return "ty";
    case Dof::TZ: return "tz";
    case Dof::RX: return "rx";
    case Dof::RY: return "ry";
    case Dof::RZ: return "rz";
  }
  return "?";
}

inline bool is_rotation(Dof d) noexcept { return d == Dof::RX || d == Dof::RY || d == Dof::RZ; }
inline int axis_of(Dof d) noexcept { return static_cast<int>(d) % 3; }

namespace detail {

inline constexpr double kPi = 3.14159265358979323846;

inline bool parse_dof(std::string_view s, Dof& d) noexcept {
  static constexpr std::pair<std::string_view, Dof> kNames[] = {
      {"tx", Dof::TX}, {"ty", Dof::TY}, {"tz", Dof::TZ}, {"rx", Dof::RX}, {"ry", Dof::RY}, {"rz", Dof::RZ}};
  for (const auto& [n, v] : kNames)
    if (iequals(s, n)) {
      d = v;
      return true;
    }
  return false;
}

/// A rotation order string ("XYZ", any permutation, any case) -> axis indices.
inline bool parse_axis_order(std::string_view s, std::array<int, 3>& order) noexcept {
  if (s.size() != 3) return false;
  bool seen[3] = {false, false, false};
  for (std::size_t i = 0; i < 3; ++i) {
    const char c = static_cast<char>(s[i] | 0x20);
    if (c < 'x' || c > 'z' || seen[c - 'x']) return false;
    order[i] = c - 'x';
    seen[c - 'x'] = true;
  }
  return true;
}

/// Rotation for Euler angles (radians, angle[i] about axis i) applied in `order`,
/// first listed first: "XYZ" -> Rz * Ry * Rx (column vectors). This is the
/// Acclaim/CMU convention for `axis` and for the AMC dof angles.
inline Eigen::Matrix3d euler_rotation(const Eigen::Vector3d& angle, const std::array<int, 3>& order) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int a : order) R = Eigen::AngleAxisd(angle[a], Eigen::Vector3d::Unit(a)).toRotationMatrix() * R;
  return R;
}

}  // namespace detail

struct AsfBone {
  std::string name;
  int id = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit vector in the ASF (global rest) frame
  double length = 0;                                   ///< file units
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();      ///< radians, angle about x, y, z
  std::array<int, 3> axis_order{0, 1, 2};              ///< "XYZ" = {0,1,2}
  std::vector<Dof> dofs;                               ///< in the order the AMC lists values
  std::vector<std::pair<double, double>> limits;       ///< one per dof, file angle units (not enforced)
  int parent = -1;                                     ///< bone index, -1 = the root
  std::vector<int> children;
  std::size_t line = 0;                                ///< line of its "name" in the ASF

  /// C of the Acclaim spec: the bone's local axes in the rest frame.
  Eigen::Matrix3d axis_rotation() const { return detail::euler_rotation(axis, axis_order); }
};

struct AsfSkeleton {
  std::string source;  ///< file the skeleton came from (error messages)
  std::string name;
  double length_unit = 1.0;  ///< ":units length" (CMU: 0.45)
  double mass_unit = 1.0;
  bool degrees = true;       ///< ":units angle deg" (else rad)
  std::vector<Dof> root_order;                   ///< AMC root value order, e.g. TX TY TZ RX RY RZ
  std::array<int, 3> root_axis{0, 1, 2};         ///< root rotation order
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();  ///< radians
  std::vector<AsfBone> bones;  ///< in file order; parents precede children in `order`
  std::vector<int> order;      ///< bone indices, every parent before its children

  /// CMU's rule (faqs.php): metres = file length * (1 / length_unit) * 0.0254.
  double metres_per_unit() const noexcept { return 0.0254 / length_unit; }

  int find(std::string_view bone) const noexcept {
    for (std::size_t i = 0; i < bones.size(); ++i)
      if (bones[i].name == bone) return static_cast<int>(i);
    return -1;
  }
};

namespace detail {

inline void parse_angles3(const TextReader& r, const std::vector<std::string_view>& f, std::size_t first,
                          double to_rad, Eigen::Vector3d& out, const std::string& what) {
  if (f.size() < first + 3) r.fail("expected 3 numbers for " + what + ", got " + std::to_string(f.size() - first));
  for (int i = 0; i < 3; ++i) out[i] = r.to_double(f[first + static_cast<std::size_t>(i)], what + " (number)") * to_rad;
}

inline void parse_bone(TextReader& r, AsfSkeleton& s, std::vector<std::string_view>& f) {
  AsfBone b;
  std::string_view line;
  bool have_dir = false, have_len = false;
  const std::size_t begin_line = r.line_number();
  const double to_rad = s.degrees ? kPi / 180.0 : 1.0;
  while (true) {
    if (!r.next_content_line(line)) r.fail_at(begin_line, "bone block opened by 'begin' has no 'end' (file ends)");
    TextReader::split(line, f);
    const std::string_view key = f[0];
    if (key == "end") break;
    if (key == "id") {
      if (f.size() != 2) r.fail("expected 'id <integer>'");
      b.id = static_cast<int>(r.to_long(f[1], "bone id (integer)"));
    } else if (key == "name") {
      if (f.size() != 2) r.fail("expected 'name <bone>'");
      b.name = std::string(f[1]);
      b.line = r.line_number();
    } else if (key == "direction") {
      if (f.size() != 4) r.fail("expected 'direction x y z'");
      for (int i = 0; i < 3; ++i) b.direction[i] = r.to_double(f[static_cast<std::size_t>(i) + 1], "direction component (number)");
      const double n = b.direction.norm();
      if (!(n > 1e-9) || !std::isfinite(n)) r.fail("expected a non-zero finite bone direction");
      b.direction /= n;
      have_dir = true;
    } else if (key == "length") {
      if (f.size() != 2) r.fail("expected 'length <number>'");
      b.length = r.to_double(f[1], "bone length (number)");
      if (!(b.length >= 0) || !std::isfinite(b.length)) r.fail("expected a finite non-negative bone length");
      have_len = true;
    } else if (key == "axis") {
      if (f.size() != 5) r.fail("expected 'axis ax ay az ORDER' (e.g. 'axis 0 0 20 XYZ')");
      parse_angles3(r, f, 1, to_rad, b.axis, "bone axis angle");
      if (!parse_axis_order(f[4], b.axis_order)) r.fail("expected an axis order such as XYZ, got '" + std::string(f[4]) + "'");
    } else if (key == "dof") {
      if (f.size() < 2 || f.size() > 4) r.fail("expected 'dof' followed by 1 to 3 of rx ry rz");
      for (std::size_t i = 1; i < f.size(); ++i) {
        Dof d;
        if (!parse_dof(f[i], d)) r.fail("expected a dof rx, ry or rz, got '" + std::string(f[i]) + "'");
        if (!is_rotation(d)) r.fail("translation dof '" + std::string(f[i]) + "' on a bone is not supported (only the root translates)");
        b.dofs.push_back(d);
      }
    } else if (key == "limits") {
      // "(lo hi)" per dof, the first on this line, the rest on following lines.
      for (std::size_t k = 0; k < b.dofs.size(); ++k) {
        if (k > 0) {
          if (!r.next_content_line(line)) r.fail("expected " + std::to_string(b.dofs.size()) + " limit pairs (file ends)");
          TextReader::split(line, f);
        }
        std::string joined;
        for (std::size_t i = (k == 0 ? 1 : 0); i < f.size(); ++i) joined += std::string(f[i]) + " ";
        for (char& c : joined)
          if (c == '(' || c == ')') c = ' ';
        std::vector<std::string_view> g;
        TextReader::split(joined, g);
        if (g.size() != 2) r.fail("expected a limit pair '(lo hi)'");
        double lo = 0, hi = 0;
        auto lim = [&](std::string_view t, double& v) {
          if (iequals(t, "inf") || iequals(t, "-inf")) v = (t[0] == '-' ? -1.0 : 1.0) * HUGE_VAL;
          else v = r.to_double(t, "limit (number)");
        };
        lim(g[0], lo);
        lim(g[1], hi);
        b.limits.emplace_back(lo, hi);
      }
    } else if (key == "bodymass" || key == "cofmass") {
      // mass properties: not needed for kinematics
    } else {
      r.fail("unknown bone field '" + std::string(key) + "' (expected id, name, direction, length, axis, dof, limits or end)");
    }
  }
  if (b.name.empty()) r.fail_at(begin_line, "bone block has no 'name'");
  if (!have_dir) r.fail_at(begin_line, "bone '" + b.name + "' has no 'direction'");
  if (!have_len) r.fail_at(begin_line, "bone '" + b.name + "' has no 'length'");
  if (b.name == "root") r.fail_at(b.line, "a bone may not be called 'root'");
  if (s.find(b.name) >= 0) r.fail_at(b.line, "bone '" + b.name + "' defined twice");
  s.bones.push_back(std::move(b));
}

}  // namespace detail

/// Parses ASF text. `source` names the file in errors. Throws ParseError.
inline AsfSkeleton parse_asf(std::string_view text, const std::string& source) {
  AsfSkeleton s;
  s.source = source;
  TextReader r(text, source);
  std::vector<std::string_view> f;
  std::string_view line;
  bool have_units = false, have_length = false, have_root = false, have_bones = false, have_hier = false;
  bool have_order = false;
  std::string section;
  std::vector<char> linked;     // bone has a parent in :hierarchy
  std::vector<int> root_children;
  while (r.next_content_line(line)) {
    TextReader::split(line, f);
    if (f[0].front() == ':') {
      section = std::string(f[0]);
      if (section == ":version" || section == ":name") {
        if (section == ":name" && f.size() > 1) s.name = std::string(f[1]);
      } else if (section == ":units") {
        have_units = true;
      } else if (section == ":documentation") {
        // free text until the next keyword line
        while (r.next_content_line(line)) {
          if (line.front() == ':') {
            r.unread(line);
            break;
          }
        }
      } else if (section == ":root") {
        have_root = true;
      } else if (section == ":bonedata") {
        if (!have_units || !have_length) r.fail("':bonedata' before ':units' with 'length': expected the units first (lengths depend on them)");
        have_bones = true;
      } else if (section == ":hierarchy") {
        if (!have_bones) r.fail("':hierarchy' before ':bonedata': expected the bones first");
        have_hier = true;
      } else {
        r.fail("unknown ASF section '" + section + "' (expected :version, :name, :units, :documentation, :root, :bonedata or :hierarchy)");
      }
      continue;
    }
    if (section == ":units") {
      if (f.size() != 2) r.fail("expected '<quantity> <value>' in :units");
      if (f[0] == "length") {
        s.length_unit = r.to_double(f[1], "length unit (number)");
        if (!(s.length_unit > 0) || !std::isfinite(s.length_unit)) r.fail("expected a positive length unit");
        have_length = true;
      } else if (f[0] == "mass") {
        s.mass_unit = r.to_double(f[1], "mass unit (number)");
      } else if (f[0] == "angle") {
        if (iequals(f[1], "deg")) s.degrees = true;
        else if (iequals(f[1], "rad")) s.degrees = false;
        else r.fail("expected angle unit 'deg' or 'rad', got '" + std::string(f[1]) + "'");
      } else {
        r.fail("unknown unit '" + std::string(f[0]) + "' (expected mass, length or angle)");
      }
    } else if (section == ":root") {
      const double to_rad = s.degrees ? detail::kPi / 180.0 : 1.0;
      if (f[0] == "order") {
        s.root_order.clear();
        for (std::size_t i = 1; i < f.size(); ++i) {
          Dof d;
          if (!detail::parse_dof(f[i], d)) r.fail("expected a root dof TX TY TZ RX RY RZ, got '" + std::string(f[i]) + "'");
          s.root_order.push_back(d);
        }
        if (s.root_order.empty() || s.root_order.size() > 6) r.fail("expected 1 to 6 root dofs after 'order'");
        have_order = true;
      } else if (f[0] == "axis") {
        if (f.size() != 2 || !detail::parse_axis_order(f[1], s.root_axis)) r.fail("expected 'axis XYZ' (a rotation order)");
      } else if (f[0] == "position") {
        detail::parse_angles3(r, f, 1, 1.0, s.root_position, "root position");
      } else if (f[0] == "orientation") {
        detail::parse_angles3(r, f, 1, to_rad, s.root_orientation, "root orientation");
      } else {
        r.fail("unknown root field '" + std::string(f[0]) + "' (expected order, axis, position or orientation)");
      }
    } else if (section == ":bonedata") {
      if (f[0] != "begin") r.fail("expected 'begin' of a bone block in :bonedata, got '" + std::string(f[0]) + "'");
      detail::parse_bone(r, s, f);
    } else if (section == ":hierarchy") {
      if (f[0] == "begin") continue;
      if (f[0] == "end") {
        section.clear();
        continue;
      }
      if (linked.size() != s.bones.size()) linked.assign(s.bones.size(), 0);
      int parent = -1;
      if (f[0] != "root") {
        parent = s.find(f[0]);
        if (parent < 0) r.fail("unknown bone '" + std::string(f[0]) + "' in :hierarchy (not in :bonedata)");
      }
      for (std::size_t i = 1; i < f.size(); ++i) {
        const int c = s.find(f[i]);
        if (c < 0) r.fail("unknown bone '" + std::string(f[i]) + "' in :hierarchy (not in :bonedata)");
        AsfBone& cb = s.bones[static_cast<std::size_t>(c)];
        if (linked[static_cast<std::size_t>(c)] || c == parent)
          r.fail("bone '" + cb.name + "' given a second parent in :hierarchy");
        cb.parent = parent;
        if (parent >= 0) s.bones[static_cast<std::size_t>(parent)].children.push_back(c);
        else root_children.push_back(c);
        linked[static_cast<std::size_t>(c)] = 1;
      }
    } else {
      r.fail("data outside any ASF section: expected a ':keyword' line first");
    }
  }
  // A missing section is reported at the last line: that is where it was looked for.
  const std::size_t eof = r.line_number();
  if (!have_units) r.fail_at(eof, "missing ':units' section (expected 'length' to convert to metres; file ends)");
  if (!have_length) r.fail_at(eof, "missing 'length' in ':units' (needed to convert to metres; file ends)");
  if (!have_root) r.fail_at(eof, "missing ':root' section (file ends)");
  if (!have_order) r.fail_at(eof, "missing 'order' in ':root' (expected e.g. 'order TX TY TZ RX RY RZ'; file ends)");
  if (!have_bones || s.bones.empty()) r.fail_at(eof, "missing ':bonedata' section or it holds no bone (file ends)");
  if (!have_hier) r.fail_at(eof, "missing ':hierarchy' section (file ends)");
  // Each bone must be linked exactly once; build a parents-first order.
  for (std::size_t i = 0; i < s.bones.size(); ++i)
    if (linked.size() != s.bones.size() || !linked[i]) r.fail_at(s.bones[i].line, "bone '" + s.bones[i].name + "' is not linked in ':hierarchy'");
  s.order.clear();
  std::vector<int> stack;
  for (auto it = root_children.rbegin(); it != root_children.rend(); ++it) stack.push_back(*it);
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    s.order.push_back(b);
    for (int c : s.bones[static_cast<std::size_t>(b)].children) stack.push_back(c);
  }
  if (s.order.size() != s.bones.size()) r.fail_at(eof, "':hierarchy' has a cycle: expected a tree below the root");
  for (const AsfBone& b : s.bones)
    if (!b.limits.empty() && b.limits.size() != b.dofs.size())
      r.fail_at(b.line, "bone '" + b.name + "': " + std::to_string(b.dofs.size()) + " dof but " +
                            std::to_string(b.limits.size()) + " limit pairs");
  return s;
}

/// Reads and parses an ASF file. Throws ParseError (missing file included).
inline AsfSkeleton load_asf(const std::filesystem::path& file) {
  const std::string text = read_text_file(file);
  return parse_asf(text, file.string());
}

}  // namespace act::mocap
