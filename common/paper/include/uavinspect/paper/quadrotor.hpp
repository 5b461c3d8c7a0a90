#pragma once
/// @file quadrotor.hpp The nonlinear quadrotor of eqs. (1)-(4), driven through the feedback
/// linearisation of eq. (5) by an attitude controller, with thrust and tilt limits. The world
/// simulator integrates it instead of the double integrator (6) when asked; the agents keep
/// commanding the acceleration u of eq. (6), which (5) turns into thrust and desired attitude.
/// Frames: E earth-fixed, z up; B body-fixed at the centre of mass (Section II). Units SI.
#include <Eigen/Core>

#include "uavinspect/base/types.hpp"
#include "uavinspect/paper/dynamics.hpp"

namespace uavinspect {

using Mat3 = Eigen::Matrix3d;

struct QuadrotorParams {
  double mass = 1.5;                      ///< m [kg], > 0
  Vec3 inertia = Vec3(0.03, 0.03, 0.05);  ///< diagonal of I [kg m^2], each > 0
  double gravity = 9.81;                  ///< g [m/s^2], > 0
  double thrust_min = 0.5;                ///< [N], >= 0: the rotors never stop
  double thrust_max = 2.5 * 1.5 * 9.81;   ///< [N], > m g: thrust-to-weight 2.5
  double max_tilt = 0.785398163397448;    ///< [rad] in (0, pi/2): 45 deg between z_B and z_E
  double attitude_frequency = 25.0;       ///< attitude loop natural frequency [rad/s], > 0
  double attitude_damping = 0.9;          ///< attitude loop damping ratio, > 0
  double max_substep = 1e-3;              ///< [s] integration and attitude-loop step, > 0
};

/// Throws InputError naming the parameter when a value is out of range; `source` prefixes the
/// message (e.g. the command-line flag group).
void validate(const QuadrotorParams& p, const std::string& source);

struct QuadrotorState {
  Vec3 p = Vec3::Zero();      ///< position [m], frame E
  Vec3 v = Vec3::Zero();      ///< velocity [m/s], frame E
  Mat3 R = Mat3::Identity();  ///< attitude: body to earth, eq. (4)
  Vec3 omega = Vec3::Zero();  ///< angular velocity Omega [rad/s], frame B
};

/// eq. (4): R(phi, theta, psi) = Rx(phi) Ry(theta) Rz(psi) (roll, pitch, yaw).
Mat3 rotation_from_euler(double roll, double pitch, double yaw);
/// The roll, pitch and yaw of eq. (4) for R (pitch in [-pi/2, pi/2]).
Vec3 euler_from_rotation(const Mat3& R);
/// The heading of the body x axis about +z from +x [rad] (the camera's yaw: a gimbal holds the
/// camera level in roll and pitch).
double heading(const Mat3& R);
/// Angle between z_B and z_E [rad].
double tilt_angle(const Mat3& R);

/// The output of eq. (5) after the limits.
struct ThrustAttitude {
  double thrust = 0.0;          ///< F [N]
  double roll_d = 0.0;          ///< phi_d [rad]
  double pitch_d = 0.0;         ///< theta_d [rad]
  bool tilt_limited = false;    ///< the horizontal part of u was scaled down to the tilt limit
  bool thrust_limited = false;  ///< F was clamped to [thrust_min, thrust_max]
};

/// eq. (5): F = m (u_z + g) / (c_theta c_phi) with the current roll/pitch, and
/// phi_d = atan(-u_y / (u_z + g)), theta_d = atan(u_x c_phi_d / (u_z + g)) (the desired roll in
/// c_phi, so that R(phi_d, theta_d, 0) e3 is parallel to u + g e3). Limits, in this order:
/// u_z + g >= thrust_min / m (no free fall commanded); the horizontal part of u + g e3 scaled so
/// that the tilt is at most max_tilt (altitude has priority); F clamped to
/// [thrust_min, thrust_max].
ThrustAttitude feedback_linearisation(const Vec3& u, const Mat3& R, const QuadrotorParams& p);

/// The attitude controller: torque tau of eq. (3) that drives R to R_d = R(phi_d, theta_d,
/// yaw_d) with Omega_d = 0 (the paper fixes yaw_d = 0; in eq. (4)'s order Rz comes last, so
/// R_d e3 does not depend on yaw_d and eq. (5)'s thrust direction holds for any yaw), on SO(3): tau
/// = -K_R e_R - K_W Omega + Omega x I Omega, with e_R = vee(R_d^T R - R^T R_d) / 2, K_R = I w^2,
/// K_W = 2 zeta w I (w, zeta the attitude loop's frequency and damping), so the closed loop is
/// Omega' = -w^2 e_R - 2 zeta w Omega.
Vec3 attitude_torque(const QuadrotorState& s, double roll_d, double pitch_d,
                     const QuadrotorParams& p, double yaw_d = 0.0);

/// One UAV of eqs. (1)-(3). step() holds the command u over dt (zero-order hold, as for the
/// double integrator) and runs eq. (5) and the attitude loop at every substep of at most
/// max_substep: semi-implicit Euler for v, p and Omega, the exponential map for R. Yaw (not in
/// the paper): the reference yaw integrates `yaw_rate` [rad/s] (already limited by the caller)
/// and the attitude loop tracks it.
class Quadrotor {
 public:
  /// Precondition: validate(params) passes. Starts level and at rest at `p`.
  Quadrotor(const QuadrotorParams& params, const Vec3& p);
  void step(const Vec3& u, double dt, double yaw_rate = 0.0);
  [[nodiscard]] const QuadrotorState& state() const { return s_; }
  [[nodiscard]] KinematicState kinematic() const { return {s_.p, s_.v}; }
  /// The last substep's eq. (5) output.
  [[nodiscard]] const ThrustAttitude& last_command() const { return last_; }
  /// Largest tilt seen so far [rad].
  [[nodiscard]] double peak_tilt() const { return peak_tilt_; }

 private:
  QuadrotorParams p_;
  QuadrotorState s_;
  ThrustAttitude last_;
  double peak_tilt_ = 0.0;
  double yaw_ref_ = 0.0;  ///< [rad] the attitude loop's yaw reference (unwrapped)
};

}  // namespace uavinspect
