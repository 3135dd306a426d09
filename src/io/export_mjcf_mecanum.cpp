// The MuJoCo physics model with mecanum rollers (docs/mujoco.md).
//
// Roller geometry. A wheel of radius R carries n rollers of radius r_r whose
// centres sit at r_c = R - r_r from the hub axis, 2 pi / n apart. The roller at
// the bottom has its axis a0 = (cos g, sin g, 0) in V (g the roller angle):
// the wheel's contact point may slide freely across a0 but not along it, so
// (v_x - w R) cos g + v_y sin g = 0, i.e. w R = v_x + v_y tan g: eq. 2.28's
// wheel row. Roller k is the bottom one turned by 2 pi k / n about y.
// A capsule's lowest point, with its centre turned by phi from the bottom, is
// r_c cos(phi) + l |cos g| sin(phi) + r_r below the hub (l = half-length);
// asking this to be R where the next roller takes over (phi = pi / n) gives
// l = r_c (1 - cos(pi/n)) / (|cos g| sin(pi/n)): the rolling radius stays
// within a fraction of a millimetre of R all the way round.
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "mjcf_writer.hpp"
#include "xml_text.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"

namespace omniwbc {
namespace {

using mjcf::v3;

bool positiveDefinite(const Mat3& I) {
  return Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0;
}

/// a - b, both expressed in the same frame (the inverse of Inertia::operator+);
/// `rest` names what remains, `parts` what is taken out, for the messages.
Inertia minus(const Inertia& a, const Inertia& b, const std::string& where, const char* rest, const char* parts) {
  Inertia r;
  r.mass = a.mass - b.mass;
  if (!(r.mass > 0)) throw Error(where, fmt::format("the {} weigh as much as the {} they are part of", parts, rest));
  r.com = (a.mass * a.com - b.mass * b.com) / r.mass;
  Inertia shell{r.mass, r.com, Mat3::Zero()};
  r.I_com = a.aboutOrigin() - b.aboutOrigin() - shell.aboutOrigin();
  if (!positiveDefinite(r.I_com))
    throw Error(where, fmt::format("the {} inertia without the {} is not positive definite", rest, parts));
  return r;
}

/// A solid disc of mass m, radius r and width w about its centre, axle along y.
Inertia disc(double m, double r, double w) {
  Inertia d;
  d.mass = m;
  const double axle = m * r * r / 2, other = m * (3 * r * r + w * w) / 12;
  d.I_com = Vec3(other, axle, other).asDiagonal();
  return d;
}

struct RollerSet {
  double r_r, r_c, half_length;
  std::vector<Vec3> centre, axis;  // in the hub frame (axes of V)
  double mass;
};

RollerSet rollers(const MecanumWheel& w, const MecanumMjcfOptions& o, double wheel_mass) {
  RollerSet s;
  const int n = o.rollers_per_wheel;
  const double beta = std::numbers::pi / n;
  s.r_r = o.roller_radius_fraction * w.radius;
  s.r_c = w.radius - s.r_r;
  s.half_length = s.r_c * (1 - std::cos(beta)) / (std::abs(std::cos(w.roller_angle)) * std::sin(beta));
  s.mass = o.roller_mass_fraction * wheel_mass / n;
  const Vec3 a0(std::cos(w.roller_angle), std::sin(w.roller_angle), 0.0);
  for (int k = 0; k < n; ++k) {
    const Mat3 R = Eigen::AngleAxisd(2 * beta * k, Vec3::UnitY()).toRotationMatrix();
    s.centre.push_back(R * Vec3(0, 0, -s.r_c));
    s.axis.push_back(R * a0);
  }
  return s;
}

Mat3 rollerInertia(const RollerSet& s, const Vec3& a) {
  const double L = 2 * (s.half_length + s.r_r);
  const double along = s.mass * s.r_r * s.r_r / 2, across = s.mass * (3 * s.r_r * s.r_r + L * L) / 12;
  return across * (Mat3::Identity() - a * a.transpose()) + along * a * a.transpose();
}

std::string full(const Mat3& I) {
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                     I(1, 2));
}

void checkOptions(const Model& m, const MecanumMjcfOptions& o) {
  const std::string w = m.source + ": mecanum MJCF";
  if (m.n_base != Model::kBaseDofs || m.wheels.empty()) throw Error(w, "the robot has no mecanum wheels");
  if (!(o.timestep > 0 && o.timestep <= 0.01)) throw Error(w, "timestep must be in (0, 0.01] s");
  if (o.rollers_per_wheel < 6 || o.rollers_per_wheel > 64) throw Error(w, "rollers_per_wheel must be 6..64");
  if (!(o.roller_radius_fraction > 0.05 && o.roller_radius_fraction < 0.5))
    throw Error(w, "roller_radius_fraction must be in (0.05, 0.5)");
  if (!(o.roller_mass_fraction > 0 && o.roller_mass_fraction < 1)) throw Error(w, "roller_mass_fraction must be in (0, 1)");
  if (!(o.friction > 0)) throw Error(w, "friction must be positive");
  if (!(o.wheel_time_constant > 0)) throw Error(w, "wheel_time_constant must be positive");
  if (!(o.wheel_torque_max >= 0)) throw Error(w, "wheel_torque_max must be >= 0");
  if (o.wheel_torque_max > 0 && o.integrator == MecanumMjcfOptions::Integrator::Euler)
    throw Error(w, "a torque-limited wheel servo needs the implicit integrator");
  for (const Obstacle& b : o.obstacles) {
    const std::string where = "obstacle '" + b.name + "': ";
    if (!b.center.allFinite() || !b.half_size.allFinite() || !(b.half_size.array() > 0).all())
      throw Error(w, where + "centre and half sizes must be finite, sizes positive");
    if (b.kind == Obstacle::Kind::Human &&
        !(b.stiffness > 0 && b.mass > 0 && b.damping_ratio >= 0 && b.stance_hz >= 0 && b.radius > 0 &&
          b.half_height > 0 && std::isfinite(b.stiffness * b.mass * b.stance_hz * b.radius * b.half_height) &&
          std::abs(b.axis.norm() - 1) < 1e-6 && std::abs(b.axis.z()) < 1e-9))
      throw Error(w, where + "a human body needs stiffness, mass, radius, half_height > 0, damping_ratio, "
                             "stance_hz >= 0 and a horizontal unit axis");
  }
}

/// One roller body k of a wheel: its hinge along the roller axis, inertia and capsule.
void writeRoller(std::ostream& out, const MecanumWheel& w, const RollerSet& rs, int k) {
  const Vec3& a = rs.axis[k];
  out << fmt::format("        <body name=\"{}\" pos=\"{}\">\n", detail::xmlEscape(MecanumMjcfNames::roller(w.name, k)), v3(rs.centre[k]));
  out << fmt::format("          <joint class=\"roller\" name=\"{}\" axis=\"{}\"/>\n",
                     detail::xmlEscape(MecanumMjcfNames::roller(w.name, k)), v3(a));
  out << fmt::format("          <inertial pos=\"0 0 0\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n", rs.mass,
                     full(rollerInertia(rs, a)));
  out << fmt::format("          <geom class=\"roller\" size=\"{:.17g}\" fromto=\"{} {}\"/>\n", rs.r_r,
                     v3(-rs.half_length * a), v3(rs.half_length * a));
  out << "        </body>\n";
}

// The stages of exportMjcfMecanum, in the order of the file they write.

/// The robot's masses as the physics model needs them.
struct MecanumInertias {
  std::vector<Inertia> wheels;  ///< each about its hub, axle along y
  Inertia chassis;              ///< the lumped chassis body without the wheels
  double total_mass = 0;        ///< of the whole robot
};

/// omniwbc lumps the wheels into the chassis (section 3.1.2); here they are bodies of their own.
MecanumInertias splitWheelsFromChassis(const Model& m) {
  const int C = Model::kChassisBody;
  const std::string where = m.source + ": chassis '" + m.body_names[C] + "'";
  MecanumInertias in;
  Inertia wheels_total;
  const double lumped_mass = m.body_inertia[C].mass;
  for (const MecanumWheel& w : m.wheels) {
    Inertia wi = w.inertia.mass > 0 ? w.inertia : disc(0.02 * lumped_mass, w.radius, 0.3 * w.radius);
    in.wheels.push_back(wi);
    wheels_total = wheels_total + wi.expressedIn(SE3(Mat3::Identity(), w.position));
  }
  in.chassis = minus(m.body_inertia[C], wheels_total, where, "chassis", "wheels");
  // Wheels of unknown mass were taken out of the chassis, so the total is the model's.
  for (int i = 0; i < m.nv; ++i) in.total_mass += m.body_inertia[i].mass;
  return in;
}

/// The wheel servos: tau = kv (w_cmd - w), kv = J / T with J the wheel's share
/// of the robot's translational inertia seen at the axle plus its own.
std::vector<double> wheelServoGains(const Model& m, const MecanumMjcfOptions& o, const MecanumInertias& in) {
  std::vector<double> kv;
  for (std::size_t wi = 0; wi < m.wheels.size(); ++wi)
    kv.push_back((in.total_mass * m.wheels[wi].radius * m.wheels[wi].radius / static_cast<double>(m.wheels.size()) +
                  in.wheels[wi].I_com(1, 1)) /
                 o.wheel_time_constant);
  return kv;
}

/// Without a torque limit a servo is written as joint damping kv (which both
/// integrators treat implicitly) plus a motor whose control is kv w_cmd; with
/// one, as a velocity actuator with that force range.
bool servoAsDamping(const MecanumMjcfOptions& o) { return o.wheel_torque_max == 0; }

/// <mujoco>, compiler, options, visual, assets and the default classes.
void writeHeaderAndAssets(std::ostream& out, const Model& m, const MecanumMjcfOptions& o) {
  out << fmt::format("<mujoco model=\"{}_mecanum\">\n", detail::xmlEscape(m.name));
  out << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n";
  out << fmt::format("  <option timestep=\"{}\" gravity=\"{}\" integrator=\"{}\" cone=\"elliptic\" impratio=\"10\"/>\n",
                     o.timestep, v3(m.gravity), o.integrator == MecanumMjcfOptions::Integrator::Euler ? "Euler" : "implicit");
  out << fmt::format("  <visual><global offwidth=\"{}\" offheight=\"{}\"/><quality shadowsize=\"2048\"/></visual>\n",
                     o.image_width, o.image_height);
  out << "  <asset>\n"
         "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\".85 .86 .88\" rgb2=\".72 .74 .77\" "
         "width=\"512\" height=\"512\"/>\n"
         "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\".9 .93 .97\" rgb2=\".6 .66 .75\" "
         "width=\"256\" height=\"256\"/>\n"
         "    <material name=\"grid\" texture=\"grid\" texrepeat=\"1 1\" texuniform=\"true\"/>\n"
         "  </asset>\n";
  out << "  <default>\n"
         "    <geom contype=\"0\" conaffinity=\"0\" rgba=\".8 .8 .82 1\"/>\n"
         "    <default class=\"roller\"><geom type=\"capsule\" contype=\"2\" conaffinity=\"1\" condim=\"3\" "
      << fmt::format("friction=\"{} 0.005 0.0001\"", o.friction)
      << " rgba=\".15 .15 .17 1\"/><joint type=\"hinge\" damping=\"1e-3\" armature=\"1e-4\"/></default>\n"
         "    <default class=\"link\"><geom contype=\"2\" conaffinity=\"1\" rgba=\".93 .93 .95 1\"/></default>\n"
         "    <default class=\"shell\"><geom contype=\"4\" conaffinity=\"0\" rgba=\".78 .12 .12 1\"/></default>\n"
         // Obstacles touch the links and rollers (contype 2) and the shell (4), not the floor.
         "    <default class=\"obstacle\"><geom type=\"box\" contype=\"8\" conaffinity=\"6\" condim=\"3\" "
         "solref=\"0.004 1\"/></default>\n"
         "  </default>\n";
}

/// Opens the world: a light and the floor plane.
void writeFloor(std::ostream& out) {
  out << "  <worldbody>\n";
  out << "    <light directional=\"true\" pos=\"0 0 5\" dir=\"-0.3 -0.3 -1\" diffuse=\".8 .8 .8\" castshadow=\"true\"/>\n";
  out << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\" material=\"grid\" contype=\"1\" conaffinity=\"1\" "
         "condim=\"3\"/>\n";
}

/// Opens the chassis body on its free joint, with its inertia and frames as sites.
void writeChassis(std::ostream& out, const Model& m, const Inertia& chassis) {
  const int C = Model::kChassisBody;
  out << fmt::format("    <body name=\"{}\" pos=\"0 0 {:.17g}\">\n", detail::xmlEscape(m.body_names[C]), m.base_height);
  out << fmt::format("      <freejoint name=\"{}\"/>\n", MecanumMjcfNames::kFreeJoint);
  mjcf::inertial(out, "      ", chassis);
  mjcf::sites(out, "      ", m, C);
}

/// The shell: a box over the wheel layout, from the wheel axles up to the arm mount (visual only).
void writeShell(std::ostream& out, const Model& m) {
  const int C = Model::kChassisBody;
  double xw = 0, yw = 0, zw = 0, rw = 0;
  for (const MecanumWheel& w : m.wheels) {
    xw = std::max(xw, std::abs(w.position.x()));
    yw = std::max(yw, std::abs(w.position.y()));
    zw = w.position.z();
    rw = std::max(rw, w.radius);
  }
  // From the wheel axles up to the arm mount, like the report's replay.
  const double top = m.arm_base_frame >= 0 && m.frames[m.arm_base_frame].body == C
                         ? std::max(zw + 0.2, m.frames[m.arm_base_frame].placement.p.z())
                         : zw + 2 * rw;
  out << fmt::format("      <geom class=\"shell\" type=\"box\" size=\"{:.4f} {:.4f} {:.4f}\" pos=\"0 0 {:.4f}\"/>\n",
                     xw + rw, std::max(0.05, yw - 0.35 * rw), (top - zw) / 2, (top + zw) / 2);
}

/// The arm's pedestal: from the arm base frame A to the first arm joint.
void writePedestal(std::ostream& out, const Model& m, const MecanumMjcfOptions& o) {
  const int C = Model::kChassisBody;
  if (m.arm_base_frame >= 0 && m.frames[m.arm_base_frame].body == C)
    for (int c = 0; c < m.nv; ++c) {
      if (m.parent[c] != C) continue;
      const Vec3 from = m.frames[m.arm_base_frame].placement.p, to = m.joint_placement[c].p;
      const double r = o.link_radius * 1.3;
      if ((to - from).norm() < r)  // the arm sits on A itself (UR5e): MuJoCo refuses a zero-length capsule
        out << fmt::format("      <geom class=\"link\" type=\"sphere\" size=\"{}\" pos=\"{}\"/>\n", r,
                           v3((from + to) / 2));
      else
        out << fmt::format("      <geom class=\"link\" type=\"capsule\" size=\"{}\" fromto=\"{} {}\"/>\n", r,
                           v3(from), v3(to));
    }
}

/// A wheel body: the hub on its hinge (`hinge_damping`: the servo gain when written as damping)
/// and its rollers, placed as the geometry at the top of this file derives (eq. 2.28's wheel row).
void writeWheel(std::ostream& out, const Model& m, const MecanumWheel& w, const Inertia& wheel_inertia,
                const MecanumMjcfOptions& o, double hinge_damping) {
  const RollerSet rs = rollers(w, o, wheel_inertia.mass);
  // The hub takes what the rollers do not carry, so wheel = hub + rollers exactly.
  Inertia wheel = wheel_inertia, all_rollers;
  wheel.com.setZero();
  for (int k = 0; k < o.rollers_per_wheel; ++k)
    all_rollers = all_rollers + Inertia{rs.mass, rs.centre[k], rollerInertia(rs, rs.axis[k])};
  Inertia hub = minus(wheel, all_rollers, m.source + ": wheel '" + w.name + "'", "wheel", "rollers");
  hub.com.setZero();  // the rollers sit symmetrically: only rounding is removed
  out << fmt::format("      <body name=\"{}\" pos=\"{}\">\n", detail::xmlEscape(w.name), v3(w.position));
  out << fmt::format("        <joint name=\"{}\" type=\"hinge\" axis=\"0 1 0\" damping=\"{:.17g}\"/>\n", detail::xmlEscape(w.name),
                     hinge_damping);
  mjcf::inertial(out, "        ", hub);
  out << fmt::format("        <geom type=\"cylinder\" size=\"{:.4f} {:.4f}\" quat=\"0.70710678 0.70710678 0 0\" "
                     "rgba=\".55 .56 .6 1\"/>\n",
                     rs.r_c * 0.95, 0.35 * w.radius);
  for (int k = 0; k < o.rollers_per_wheel; ++k) writeRoller(out, w, rs, k);
  out << "      </body>\n";
}

void writeObstacles(std::ostream& out, const MecanumMjcfOptions& o);

/// The arm's bodies below the chassis, then closes the chassis and the world.
void writeArmAndClose(std::ostream& out, const Model& m, const MecanumMjcfOptions& o) {
  for (int i = 0; i < m.nv; ++i)
    if (m.parent[i] == Model::kChassisBody) mjcf::bodyTree(out, m, i, 3, o.joint_limits, o.link_radius);
  out << "    </body>\n";
  writeObstacles(out, o);
  out << "  </worldbody>\n";
}

/// The scenario's obstacles (docs/collision.md): a fixed box is a body without
/// a joint (welded to the world) touched through MuJoCo's contacts; a human body
/// region is a cylinder of mass m_H on a slide joint along its axis, held by
/// its stance spring-damper, with no MuJoCo contact (the engine applies its
/// ISO contact spring: mujoco/mujoco_engine.cpp).
void writeObstacles(std::ostream& out, const MecanumMjcfOptions& o) {
  for (const Obstacle& b : o.obstacles) {
    const std::string name = detail::xmlEscape(MecanumMjcfNames::obstacleBody(b.name));
    out << fmt::format("    <body name=\"{}\" pos=\"{}\">\n", name, v3(b.center));
    if (b.kind == Obstacle::Kind::Human) {
      const double w = 2 * std::numbers::pi * b.stance_hz;
      out << fmt::format("      <joint name=\"{}\" type=\"slide\" axis=\"{}\" stiffness=\"{:.17g}\" damping=\"{:.17g}\" "
                         "springref=\"0\" limited=\"false\"/>\n",
                         detail::xmlEscape(MecanumMjcfNames::obstacleJoint(b.name)), v3(b.axis), b.mass * w * w,
                         2 * b.mass * w);
      const double r2 = b.radius * b.radius, h2 = b.half_height * b.half_height;  // a solid cylinder
      const double Ixy = b.mass * (3 * r2 + 4 * h2) / 12, Iz = b.mass * r2 / 2;
      out << fmt::format("      <inertial pos=\"0 0 0\" mass=\"{:.17g}\" diaginertia=\"{:.17g} {:.17g} {:.17g}\"/>\n", b.mass,
                         Ixy, Ixy, Iz);
      out << fmt::format("      <geom type=\"cylinder\" size=\"{} {}\" contype=\"0\" conaffinity=\"0\" rgba=\".93 .72 .58 1\"/>\n",
                         b.radius, b.half_height);
    } else {
      out << fmt::format("      <geom class=\"obstacle\" size=\"{}\" rgba=\".45 .47 .52 1\"/>\n", v3(b.half_size));
    }
    out << "    </body>\n";
  }
}

/// The wheel servos and the arm's torque motors, then closes the model.
void writeActuators(std::ostream& out, const Model& m, const MecanumMjcfOptions& o, const std::vector<double>& kv) {
  out << "  <actuator>\n";
  for (std::size_t wi = 0; wi < m.wheels.size(); ++wi) {
    const MecanumWheel& w = m.wheels[wi];
    if (servoAsDamping(o))
      out << fmt::format("    <motor name=\"{0}\" joint=\"{0}\"/>\n", detail::xmlEscape(w.name));
    else
      out << fmt::format("    <velocity name=\"{}\" joint=\"{}\" kv=\"{:.17g}\" forcerange=\"{} {}\"/>\n", detail::xmlEscape(w.name),
                         detail::xmlEscape(w.name), kv[wi], -o.wheel_torque_max, o.wheel_torque_max);
  }
  for (int i = m.n_base; i < m.nv; ++i) {
    const double t = m.limits[i].tau_max;
    out << fmt::format("    <motor name=\"{0}\" joint=\"{0}\"{1}/>\n", detail::xmlEscape(m.joint_names[i]),
                       std::isfinite(t) ? fmt::format(" ctrlrange=\"{0} {1}\"", -t, t) : std::string());
  }
  out << "  </actuator>\n</mujoco>\n";
}

}  // namespace

std::string exportMjcfMecanum(const Model& m, const MecanumMjcfOptions& o) {
  checkOptions(m, o);
  const MecanumInertias in = splitWheelsFromChassis(m);
  const std::vector<double> kv = wheelServoGains(m, o, in);
  std::ostringstream out;
  writeHeaderAndAssets(out, m, o);
  writeFloor(out);
  writeChassis(out, m, in.chassis);
  writeShell(out, m);
  writePedestal(out, m, o);
  for (std::size_t wi = 0; wi < m.wheels.size(); ++wi)
    writeWheel(out, m, m.wheels[wi], in.wheels[wi], o, servoAsDamping(o) ? kv[wi] : 0.0);
  writeArmAndClose(out, m, o);
  writeActuators(out, m, o, kv);
  return out.str();
}

}  // namespace omniwbc
