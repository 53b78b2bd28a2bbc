#pragma once
/// \file
/// A deliberately asymmetric quadruped URDF for the RobotModel tests: every leg has different offsets,
/// masses and full (rotated) inertia tensors; the base carries a massive payload link on a rotated fixed
/// joint, LF's thigh a massive rotated drive link, and every leg a massless fixed FOOT frame. Each
/// <link> and <joint> element is on one line, so tests can edit one element by its name (editLine).
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

namespace perceptive::test {

inline Eigen::Matrix3d rpyToMatrix(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// One <link> line with a full inertia tensor R diag(principal) Rᵀ (principal moments obey the triangle
/// inequality, so MuJoCo accepts them without balancing).
inline std::string testLink(const std::string& name, double mass, const Eigen::Vector3d& com,
                            const Eigen::Vector3d& principal, const Eigen::Vector3d& rpy_axes,
                            const Eigen::Vector3d& inertial_rpy = Eigen::Vector3d::Zero()) {
  const Eigen::Matrix3d R = rpyToMatrix(rpy_axes.x(), rpy_axes.y(), rpy_axes.z());
  const Eigen::Matrix3d I = R * principal.asDiagonal() * R.transpose();
  std::ostringstream s;
  s.precision(17);
  s << "  <link name=\"" << name << "\"><inertial><origin xyz=\"" << com.x() << " " << com.y() << " " << com.z()
    << "\" rpy=\"" << inertial_rpy.x() << " " << inertial_rpy.y() << " " << inertial_rpy.z() << "\"/><mass value=\""
    << mass << "\"/><inertia ixx=\"" << I(0, 0) << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyy=\""
    << I(1, 1) << "\" iyz=\"" << I(1, 2) << "\" izz=\"" << I(2, 2) << "\"/></inertial></link>\n";
  return s.str();
}

inline std::string testJoint(const std::string& name, const std::string& type, const std::string& parent,
                             const std::string& child, const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy,
                             const std::string& axis, double lower, double upper) {
  std::ostringstream s;
  s.precision(17);
  s << "  <joint name=\"" << name << "\" type=\"" << type << "\"><parent link=\"" << parent << "\"/><child link=\""
    << child << "\"/><origin xyz=\"" << xyz.x() << " " << xyz.y() << " " << xyz.z() << "\" rpy=\"" << rpy.x() << " "
    << rpy.y() << " " << rpy.z() << "\"/>";
  if (type != "fixed") {
    s << "<axis xyz=\"" << axis << "\"/><limit lower=\"" << lower << "\" upper=\"" << upper
      << "\" effort=\"80\" velocity=\"7.5\"/>";
  }
  s << "</joint>\n";
  return s.str();
}

/// The asymmetric test quadruped (total mass is the sum of the masses written below).
inline std::string makeTestUrdf() {
  using V = Eigen::Vector3d;
  std::string u = "<?xml version=\"1.0\"?>\n<robot name=\"asymmetric_quadruped\">\n";
  u += testLink("base", 20.3, V(0.011, -0.007, 0.021), V(0.35, 1.1, 1.25), V(0.1, -0.05, 0.2));
  u += testJoint("base_to_payload", "fixed", "base", "payload", V(-0.1, 0.02, 0.08), V(0.3, 0.2, -0.1), "", 0, 0);
  u += testLink("payload", 3.2, V(0.02, -0.01, 0.03), V(0.02, 0.03, 0.04), V(0.5, 0.1, -0.3), V(0.2, 0.0, 0.1));
  const char* legs[4] = {"LF", "RF", "LH", "RH"};
  for (int l = 0; l < 4; ++l) {
    const std::string n = legs[l];
    const double sx = (l < 2) ? 1.0 : -1.0;
    const double sy = (l % 2 == 0) ? 1.0 : -1.0;
    const double d = 0.01 * l;  // leg-dependent perturbation: no two legs alike
    u += testJoint(n + "_HAA", "revolute", "base", n + "_HIP", V(sx * 0.3 + d, sy * 0.104 - 0.3 * d, 0.2 * d),
                   V::Zero(), "1 0 0", -0.72 - d, 0.49 + d);
    u += testLink(n + "_HIP", 2.7 + 5 * d, V(sx * 0.057 + d, sy * 0.017, -0.0005 + 0.1 * d),
                  V(0.0033 + 0.1 * d * 0.01, 0.0049, 0.0058), V(0.2 + d, -0.1, 0.3 * sy));
    u += testJoint(n + "_HFE", "revolute", n + "_HIP", n + "_THIGH", V(sx * 0.06 - 0.5 * d, sy * 0.084 + d, 0.3 * d),
                   V::Zero(), "0 1 0", -9.42478, 9.42478);
    u += testLink(n + "_THIGH", 3.07 - 3 * d, V(0.0001 + d, sy * 0.031, -0.2457 + d), V(0.0042, 0.0299, 0.0303 + 0.01 * d),
                  V(-0.1 * sy, 0.15, 0.05 + d));
    u += testJoint(n + "_KFE", "revolute", n + "_THIGH", n + "_SHANK", V(0.2 * d, sy * 0.1003 - d, -0.285 - 0.5 * d),
                   V::Zero(), "0 1 0", -9.42478 + d, 9.42478);
    u += testLink(n + "_SHANK", 0.588 + 2 * d, V(sx * 0.061 - d, sy * 0.0055, -0.0807 + d),
                  V(0.00112, 0.00924 + 0.01 * d, 0.01016), V(0.25 * sy, -0.2 + d, 0.1));
    u += testJoint(n + "_FOOT_FIXED", "fixed", n + "_SHANK", n + "_FOOT",
                   V(sx * 0.088 + 0.5 * d, sy * 0.013 + 0.2 * d, -0.338 - d), V::Zero(), "", 0, 0);
    u += "  <link name=\"" + n + "_FOOT\"/>\n";
    if (l == 0) {
      u += testJoint("LF_THIGH_TO_DRIVE", "fixed", "LF_THIGH", "LF_KFE_DRIVE", V(0.01, 0.05, -0.28), V(0.4, -0.3, 1.2),
                     "", 0, 0);
      u += testLink("LF_KFE_DRIVE", 2.04, V(0.003, -0.01, 0.02), V(0.003, 0.004, 0.005), V(0.3, 0.2, 0.1),
                    V(-0.2, 0.3, 0.0));
    }
  }
  u += "</robot>\n";
  return u;
}

/// Replaces `from` by `to` in the single line of `text` that contains `key` (e.g. `name="LF_HFE"`).
/// Returns text unchanged if no line holds both.
inline std::string editLine(const std::string& text, const std::string& key, const std::string& from,
                            const std::string& to) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(key) != std::string::npos) {
      const auto pos = line.find(from);
      if (pos != std::string::npos) line.replace(pos, from.size(), to);
    }
    out += line + "\n";
  }
  return out;
}

/// Removes every line of `text` that contains `key`.
inline std::string removeLines(const std::string& text, const std::string& key) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(key) == std::string::npos) out += line + "\n";
  }
  return out;
}

}  // namespace perceptive::test
