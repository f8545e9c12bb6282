#include "gaitspace/physics/humanoid_mjcf.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "gaitspace/base/xml_escape.h"
#include "gaitspace/motion/euler.h"

namespace gaitspace::physics {

namespace {

size_t U(int i) { return static_cast<size_t>(i); }

constexpr double kWaterDensity = 1000.0;  // kg/m^3, for bodies without a bone
constexpr double kMinBone = 1e-4;         // m; shorter children get no capsule

// Visual and inertia radius of a segment's capsules, m (our choice, roughly an adult's).
double SegmentRadius(SegmentClass c) {
  switch (c) {
    case SegmentClass::kLowerTrunk: return 0.08;
    case SegmentClass::kMiddleTrunk: return 0.09;
    case SegmentClass::kUpperTrunk: return 0.08;
    case SegmentClass::kHead: return 0.06;
    case SegmentClass::kUpperArm: return 0.04;
    case SegmentClass::kForearm: return 0.035;
    case SegmentClass::kHand: return 0.03;
    case SegmentClass::kThigh: return 0.065;
    case SegmentClass::kShank: return 0.05;
    case SegmentClass::kFoot: return 0.03;
  }
  return 0.03;
}

// Mass, centre of mass and inertia about it, in a body frame.
struct MassProps {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// Combines parts given as (mass, centre, inertia about the centre).
MassProps Combine(const std::vector<MassProps>& parts) {
  MassProps out;
  for (const MassProps& p : parts) {
    out.mass += p.mass;
    out.com += p.mass * p.com;
  }
  out.com /= out.mass;
  for (const MassProps& p : parts) {
    const Eigen::Vector3d r = p.com - out.com;
    out.inertia += p.inertia + p.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return out;
}

MassProps Cylinder(double mass, const Eigen::Vector3d& to, double radius) {
  const double L = to.norm();
  const Eigen::Vector3d a = to / L;
  const double axial = 0.5 * mass * radius * radius;
  const double perp = mass * (3 * radius * radius + L * L) / 12.0;
  return {mass, 0.5 * to, perp * (Eigen::Matrix3d::Identity() - a * a.transpose()) + axial * a * a.transpose()};
}

MassProps Box(double mass, const SoleBox& box) {
  const Eigen::Vector3d s = 2.0 * box.half_size;
  const Eigen::Vector3d d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(), s.x() * s.x() + s.y() * s.y());
  const Eigen::Matrix3d R = box.X_BG.linear();
  return {mass, box.X_BG.translation(), R * (mass / 12.0 * d).asDiagonal() * R.transpose()};
}

MassProps Sphere(double mass) {
  const double r = std::cbrt(3.0 * mass / (4.0 * std::numbers::pi * kWaterDensity));
  return {mass, Eigen::Vector3d::Zero(), 0.4 * mass * r * r * Eigen::Matrix3d::Identity()};
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}
std::string QuatString(const Eigen::Quaterniond& q) {
  std::ostringstream s;
  s.precision(17);
  s << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

Eigen::Quaterniond Quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace

void AssignSites(const MjcfLayout& layout, Humanoid* h) {
  int site_count = 0;
  auto visit = [&](auto&& self, int j) -> void {
    HumanoidJoint& hj = h->joints[U(j)];
    if (hj.kind == JointKind::kEndSite) {
      hj.body_id = layout.body_of[U(h->skeleton.joint(j).parent)];
      hj.site_id = site_count++;
      return;
    }
    for (int c : layout.children[U(j)]) self(self, c);
  };
  visit(visit, layout.body_root);
}

std::string HumanoidMjcf(const Humanoid& h, const HumanoidOptions& options, const MjcfLayout& layout) {
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"gaitspace_humanoid\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << options.timestep_s << "\" gravity=\"0 0 " << -options.gravity << "\"/>\n"
    // Only the 4 sole boxes touch the floor: at most 16 box-plane contacts, 64 pyramid rows.
    // nconmax / njmax with room to spare (a full buffer is a MuJoCo warning, reported as
    // unstable); MuJoCo sizes its stack from them (njmax 1000 made every mjData 45 MB, 4.5 ms
    // to allocate and zero: most of a short rollout's cost).
    << "  <size nconmax=\"64\" njmax=\"400\"/>\n"
    << "  <default>\n"
    << "    <joint armature=\"" << options.armature << "\" damping=\"" << options.damping << "\"/>\n"
    << "    <geom contype=\"0\" conaffinity=\"0\" condim=\"3\" friction=\"" << options.friction
    << " 0.005 0.0001\" rgba=\"0.7 0.6 0.5 1\"/>\n"
    << "    <site size=\"0.01\"/>\n"
    << "  </default>\n"
    << "  <worldbody>\n"
    << "    <light directional=\"true\" pos=\"0 0 5\" dir=\"0 0 -1\"/>\n"
    << "    <geom name=\"floor\" type=\"plane\" size=\"50 50 0.1\" pos=\"0 0 " << h.floor_height_m
    << "\" contype=\"1\" conaffinity=\"2\" rgba=\"0.8 0.8 0.8 1\"/>\n";
  auto emit = [&](auto&& self, int j, int depth) -> void {
    const HumanoidJoint& hj = h.joints[U(j)];
    const std::string pad(U(2 * depth + 4), ' ');
    const std::string name = base::XmlEscape(hj.body_name);
    if (hj.kind == JointKind::kEndSite) {
      x << pad << "<site name=\"" << name << "\" pos=\"" << Vec(hj.translation) << "\"/>\n";
      return;
    }
    const Eigen::Vector3d pos = hj.kind == JointKind::kFree ? layout.X_WJ0[U(j)].translation() : hj.translation;
    const Eigen::Matrix3d R = hj.kind == JointKind::kFree ? layout.X_WJ0[U(j)].linear() : hj.reference;
    x << pad << "<body name=\"" << name << "\" pos=\"" << Vec(pos) << "\" quat=\"" << QuatString(Quat(R)) << "\">\n";
    if (hj.kind == JointKind::kFree) {
      x << pad << "  <joint name=\"" << name << "\" type=\"free\" damping=\"0\"/>\n";
    } else if (hj.kind == JointKind::kBall) {
      x << pad << "  <joint name=\"" << name << "\" type=\"ball\"/>\n";
    } else if (hj.kind == JointKind::kHinge) {
      const motion::Joint& joint = h.skeleton.joint(j);
      for (int col : hj.hinge_columns) {
        const motion::Channel c = joint.channels[U(col - joint.first_channel)];
        Eigen::Vector3d axis = Eigen::Vector3d::Zero();
        axis[motion::ChannelAxis(c)] = 1.0;
        x << pad << "  <joint name=\"" << name << "_" << motion::ChannelName(c) << "\" type=\"hinge\" axis=\""
          << Vec(axis) << "\"/>\n";
      }
    }
    // Inertia.
    const HumanoidBody& body = h.bodies[U(layout.body_of[U(j)])];
    const double radius = SegmentRadius(body.segment);
    std::vector<MassProps> parts;
    if (layout.boxes.count(j) != 0) {
      double volume = 0.0;
      for (const SoleBox& b : layout.boxes.at(j)) volume += b.half_size.prod();
      for (const SoleBox& b : layout.boxes.at(j)) parts.push_back(Box(body.mass_kg * b.half_size.prod() / volume, b));
    } else {
      double length = 0.0;
      for (int c : layout.children[U(j)]) {
        if (h.joints[U(c)].translation.norm() > kMinBone) length += h.joints[U(c)].translation.norm();
      }
      for (int c : layout.children[U(j)]) {
        const Eigen::Vector3d& to = h.joints[U(c)].translation;
        if (to.norm() > kMinBone) parts.push_back(Cylinder(body.mass_kg * to.norm() / length, to, radius));
      }
      if (parts.empty()) parts.push_back(Sphere(body.mass_kg));
    }
    const MassProps mp = Combine(parts);
    x << pad << "  <inertial pos=\"" << Vec(mp.com) << "\" mass=\"" << mp.mass << "\" fullinertia=\""
      << mp.inertia(0, 0) << ' ' << mp.inertia(1, 1) << ' ' << mp.inertia(2, 2) << ' ' << mp.inertia(0, 1) << ' '
      << mp.inertia(0, 2) << ' ' << mp.inertia(1, 2) << "\"/>\n";
    // Geoms.
    bool any = false;
    for (int c : layout.children[U(j)]) {
      const Eigen::Vector3d& to = h.joints[U(c)].translation;
      if (to.norm() <= kMinBone) continue;
      x << pad << "  <geom type=\"capsule\" size=\"" << radius << "\" fromto=\"0 0 0 " << Vec(to) << "\"/>\n";
      any = true;
    }
    if (!any && layout.boxes.count(j) == 0) x << pad << "  <geom type=\"sphere\" size=\"" << radius << "\"/>\n";
    if (layout.boxes.count(j) != 0) {
      for (const SoleBox& b : layout.boxes.at(j)) {
        x << pad << "  <geom name=\"" << name << "_sole\" type=\"box\" contype=\"2\" conaffinity=\"1\" pos=\""
          << Vec(b.X_BG.translation()) << "\" quat=\"" << QuatString(Quat(b.X_BG.linear())) << "\" size=\""
          << Vec(b.half_size) << "\" rgba=\"0.3 0.3 0.6 1\"/>\n";
      }
    }
    for (int c : layout.children[U(j)]) self(self, c, depth + 1);
    x << pad << "</body>\n";
  };
  emit(emit, layout.body_root, 0);
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

}  // namespace gaitspace::physics
