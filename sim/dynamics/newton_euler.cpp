#include "sim/dynamics/newton_euler.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>

namespace llrr::sim::generic {
namespace {

using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;

// Standard D-H link transform (the paper's equation (1)).
Mat4d dh_transform(double alpha, double a, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Mat4d A;
  A << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0.0, sa, ca, d,                  //
      0.0, 0.0, 0.0, 1.0;
  return A;
}

// The chain at one configuration, everything in the base frame. Index 0 is the base frame;
// frame i (i = 1..3) sits at the distal end of link i (D-H), joint i turns about z_{i-1}.
struct Chain {
  std::array<Vec3d, kJointCount + 1> origin;
  std::array<Vec3d, kJointCount + 1> z;
  std::array<Vec3d, kJointCount + 1> com;       // com[i]: COM of link i, i >= 1
  std::array<Mat3d, kJointCount + 1> inertia;   // about the COM, base frame
  std::array<double, kJointCount + 1> mass{};
};

Chain build_chain(const RobotParams& params, const Vec3& q) {
  Chain ch;
  Mat4d T = Mat4d::Identity();
  ch.origin[0] = T.block<3, 1>(0, 3);
  ch.z[0] = T.block<3, 1>(0, 2);
  ch.com[0].setZero();
  ch.inertia[0].setZero();
  for (std::size_t i = 1; i <= kJointCount; ++i) {
    const LinkParams& link = params.links[i - 1];
    T = T * dh_transform(0.0, link.length_m, 0.0, q[static_cast<Eigen::Index>(i - 1)]);
    ch.origin[i] = T.block<3, 1>(0, 3);
    ch.z[i] = T.block<3, 1>(0, 2);
    const Mat3d R = T.block<3, 3>(0, 0);
    // The rod lies along x_i and ends at the frame origin: its COM is l - a behind it.
    const Eigen::Vector4d com_local(link.com_m - link.length_m, 0.0, 0.0, 1.0);
    ch.com[i] = (T * com_local).head<3>();
    const Mat3d I_local =
        Eigen::Vector3d(0.0, 1.0, 1.0).asDiagonal() * link_inertia_com_kg_m2(link);
    ch.inertia[i] = R * I_local * R.transpose();
    ch.mass[i] = link.mass_kg;
  }
  return ch;
}

}  // namespace

Vec3 inverse_dynamics(const RobotParams& params, const Vec3d& gravity_m_s2, const Vec3& q_rad,
                      const Vec3& qd_rad_s, const Vec3& qdd_rad_s2) {
  const Chain ch = build_chain(params, q_rad);
  std::array<Vec3d, kJointCount + 1> w, wd, a_com;
  w[0].setZero();
  wd[0].setZero();
  // A base accelerating upward at g is equivalent to gravity acting on every link.
  Vec3d a_origin = -gravity_m_s2;
  for (std::size_t i = 1; i <= kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(i - 1);
    const Vec3d& z = ch.z[i - 1];
    w[i] = w[i - 1] + qd_rad_s[k] * z;
    wd[i] = wd[i - 1] + qdd_rad_s2[k] * z + w[i - 1].cross(qd_rad_s[k] * z);
    const Vec3d p = ch.origin[i] - ch.origin[i - 1];
    a_origin = a_origin + wd[i].cross(p) + w[i].cross(w[i].cross(p));
    const Vec3d r = ch.com[i] - ch.origin[i];
    a_com[i] = a_origin + wd[i].cross(r) + w[i].cross(w[i].cross(r));
  }
  Vec3 tau;
  Vec3d f_next = Vec3d::Zero();  // force of link i+1 on link i
  Vec3d n_next = Vec3d::Zero();  // its moment about origin i
  for (std::size_t i = kJointCount; i >= 1; --i) {
    const Vec3d F = ch.mass[i] * a_com[i];
    const Vec3d N = ch.inertia[i] * wd[i] + w[i].cross(ch.inertia[i] * w[i]);
    const Vec3d f = f_next + F;
    const Vec3d n = n_next + (ch.origin[i] - ch.origin[i - 1]).cross(f_next) +
                    (ch.com[i] - ch.origin[i - 1]).cross(F) + N;
    tau[static_cast<Eigen::Index>(i - 1)] = n.dot(ch.z[i - 1]);
    f_next = f;
    n_next = n;
  }
  return tau;
}

Vec3 coriolis_qd(const RobotParams& params, const Vec3& q_rad, const Vec3& qd_rad_s) {
  return inverse_dynamics(params, Vec3d::Zero(), q_rad, qd_rad_s, Vec3::Zero());
}

Vec3 gravity(const RobotParams& params, const Vec3& q_rad) {
  const Vec3d g(params.gravity_m_s2[0], params.gravity_m_s2[1], 0.0);
  return inverse_dynamics(params, g, q_rad, Vec3::Zero(), Vec3::Zero());
}

Mat3 mass_matrix(const RobotParams& params, const Vec3& q_rad) {
  const Chain ch = build_chain(params, q_rad);
  Mat3 M = Mat3::Zero();
  for (std::size_t i = 1; i <= kJointCount; ++i) {
    Eigen::Matrix<double, 3, 3> Jv = Eigen::Matrix<double, 3, 3>::Zero();
    Eigen::Matrix<double, 3, 3> Jw = Eigen::Matrix<double, 3, 3>::Zero();
    for (std::size_t j = 1; j <= i; ++j) {
      const auto c = static_cast<Eigen::Index>(j - 1);
      Jv.col(c) = ch.z[j - 1].cross(ch.com[i] - ch.origin[j - 1]);
      Jw.col(c) = ch.z[j - 1];
    }
    M += ch.mass[i] * Jv.transpose() * Jv + Jw.transpose() * ch.inertia[i] * Jw;
  }
  return M;
}

Mat3 mass_matrix_rnea(const RobotParams& params, const Vec3& q_rad) {
  Mat3 M;
  for (Eigen::Index j = 0; j < 3; ++j) {
    M.col(j) = inverse_dynamics(params, Vec3d::Zero(), q_rad, Vec3::Zero(), Vec3::Unit(j));
  }
  return M;
}

double kinetic_energy_J(const RobotParams& params, const Vec3& q_rad, const Vec3& qd_rad_s) {
  const Chain ch = build_chain(params, q_rad);
  Vec3d w = Vec3d::Zero();
  Vec3d v_origin = Vec3d::Zero();
  double T = 0.0;
  for (std::size_t i = 1; i <= kJointCount; ++i) {
    w += qd_rad_s[static_cast<Eigen::Index>(i - 1)] * ch.z[i - 1];
    v_origin += w.cross(ch.origin[i] - ch.origin[i - 1]);
    const Vec3d v_com = v_origin + w.cross(ch.com[i] - ch.origin[i]);
    T += 0.5 * ch.mass[i] * v_com.squaredNorm() + 0.5 * w.dot(ch.inertia[i] * w);
  }
  return T;
}

}  // namespace llrr::sim::generic
