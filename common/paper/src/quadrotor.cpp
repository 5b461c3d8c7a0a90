#include "uavinspect/paper/quadrotor.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

namespace uavinspect {

namespace {

Mat3 hat(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

// exp([w]x) by Rodrigues' formula.
Mat3 exp_so3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-12) return Mat3::Identity() + hat(w);
  const Mat3 k = hat(w / a);
  return Mat3::Identity() + std::sin(a) * k + (1.0 - std::cos(a)) * k * k;
}

void check(bool ok, const std::string& source, const std::string& key, double value,
           const std::string& expected) {
  if (!ok) {
    throw InputError(source + ": " + key + ": value '" + std::to_string(value) + "': expected " +
                     expected);
  }
}

}  // namespace

void validate(const QuadrotorParams& p, const std::string& src) {
  check(p.mass > 0 && std::isfinite(p.mass), src, "mass", p.mass, "a number > 0 [kg]");
  for (int i = 0; i < 3; ++i) {
    check(p.inertia[i] > 0 && std::isfinite(p.inertia[i]), src, "inertia", p.inertia[i],
          "numbers > 0 [kg m^2]");
  }
  check(p.gravity > 0, src, "gravity", p.gravity, "a number > 0 [m/s^2]");
  check(p.thrust_min >= 0, src, "thrust_min", p.thrust_min, "a number >= 0 [N]");
  check(p.thrust_max > p.mass * p.gravity && p.thrust_max > p.thrust_min, src, "thrust_max",
        p.thrust_max,
        "a number > m g = " + std::to_string(p.mass * p.gravity) + " N (and > thrust_min)");
  check(p.thrust_min < p.mass * p.gravity, src, "thrust_min", p.thrust_min,
        "a number < m g = " + std::to_string(p.mass * p.gravity) + " N");
  check(p.max_tilt > 0 && p.max_tilt < 1.5707963267948966, src, "max_tilt", p.max_tilt,
        "an angle in (0, pi/2) [rad]");
  check(p.attitude_frequency > 0, src, "attitude_frequency", p.attitude_frequency,
        "a number > 0 [rad/s]");
  check(p.attitude_damping > 0, src, "attitude_damping", p.attitude_damping, "a number > 0");
  check(p.max_substep > 0 && p.max_substep <= 0.1, src, "max_substep", p.max_substep,
        "a number in (0, 0.1] [s]");
}

Mat3 rotation_from_euler(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(roll, Vec3::UnitX()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(yaw, Vec3::UnitZ()))
      .toRotationMatrix();
}

Vec3 euler_from_rotation(const Mat3& R) {
  // eq. (4): R(0,2) = s_theta, R(1,2) = -c_theta s_phi, R(2,2) = c_phi c_theta,
  // R(0,1) = -c_theta s_psi, R(0,0) = c_psi c_theta.
  const double pitch = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  const double roll = std::atan2(-R(1, 2), R(2, 2));
  const double yaw = std::atan2(-R(0, 1), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

double tilt_angle(const Mat3& R) { return std::acos(std::clamp(R(2, 2), -1.0, 1.0)); }

ThrustAttitude feedback_linearisation(const Vec3& u, const Mat3& R, const QuadrotorParams& p) {
  ThrustAttitude out;
  Vec3 a = u + Vec3(0, 0, p.gravity);  // u + g e3: the specific thrust wanted
  const double az_min = std::max(p.thrust_min / p.mass, 1e-3 * p.gravity);
  if (a.z() < az_min) a.z() = az_min;
  const double horizontal = std::hypot(a.x(), a.y());
  const double horizontal_max = std::tan(p.max_tilt) * a.z();
  if (horizontal > horizontal_max) {
    const double s = horizontal_max / horizontal;
    a.x() *= s;
    a.y() *= s;
    out.tilt_limited = true;
  }
  out.roll_d = std::atan(-a.y() / a.z());                         // eq. (5)
  out.pitch_d = std::atan(a.x() * std::cos(out.roll_d) / a.z());  // eq. (5)
  // c_theta c_phi of the current attitude = R(2,2) (eq. (4)); bounded away from 0.
  const double c = std::max(R(2, 2), std::cos(p.max_tilt) * 0.5);
  const double thrust = p.mass * a.z() / c;  // eq. (5)
  out.thrust = std::clamp(thrust, p.thrust_min, p.thrust_max);
  out.thrust_limited = out.thrust != thrust;
  return out;
}

Vec3 attitude_torque(const QuadrotorState& s, double roll_d, double pitch_d,
                     const QuadrotorParams& p, double yaw_d) {
  const Mat3 Rd = rotation_from_euler(roll_d, pitch_d, yaw_d);
  const Vec3 e_R = 0.5 * vee(Rd.transpose() * s.R - s.R.transpose() * Rd);
  const double w = p.attitude_frequency;
  const Vec3 Iw = p.inertia.cwiseProduct(s.omega);
  return -(w * w) * p.inertia.cwiseProduct(e_R) -
         2.0 * p.attitude_damping * w * p.inertia.cwiseProduct(s.omega) + s.omega.cross(Iw);
}

Quadrotor::Quadrotor(const QuadrotorParams& params, const Vec3& p) : p_(params) { s_.p = p; }

double heading(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

void Quadrotor::step(const Vec3& u, double dt, double yaw_rate) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / p_.max_substep - 1e-9)));
  const double h = dt / n;
  const Vec3 g(0, 0, p_.gravity);
  for (int i = 0; i < n; ++i) {
    last_ = feedback_linearisation(u, s_.R, p_);
    yaw_ref_ += h * yaw_rate;
    const Vec3 tau = attitude_torque(s_, last_.roll_d, last_.pitch_d, p_, yaw_ref_);
    // eq. (3): I Omega' = -Omega x I Omega + tau.
    const Vec3 Iw = p_.inertia.cwiseProduct(s_.omega);
    s_.omega += h * (tau - s_.omega.cross(Iw)).cwiseQuotient(p_.inertia);
    s_.R = s_.R * exp_so3(h * s_.omega);
    // eq. (2): v' = -g e3 + (1/m) R F e3; eq. (1): p' = v.
    s_.v += h * (-g + (last_.thrust / p_.mass) * s_.R.col(2));
    s_.p += h * s_.v;
    peak_tilt_ = std::max(peak_tilt_, tilt_angle(s_.R));
  }
}

}  // namespace uavinspect
