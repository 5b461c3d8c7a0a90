// The quadrotor of eqs. (1)-(4) driven through eq. (5): rotation convention, the linearisation
// itself, the limits, hover, and a large step command.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "uavinspect/paper/quadrotor.hpp"

namespace uavinspect {
namespace {

TEST(Quadrotor, RotationIsEq4AndEulerInverts) {
  const double phi = 0.3, theta = -0.2, psi = 0.7;
  const Mat3 R = rotation_from_euler(phi, theta, psi);
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta),
               cp = std::cos(psi), sp = std::sin(psi);
  Mat3 eq4;  // eq. (4) element by element
  eq4 << cp * ct, -ct * sp, st, cf * sp + cp * sf * st, cf * cp - sf * sp * st, -ct * sf,
      sf * sp - cf * cp * st, cp * sf + cf * sp * st, cf * ct;
  EXPECT_LT((R - eq4).cwiseAbs().maxCoeff(), 1e-15);
  const Vec3 e = euler_from_rotation(R);
  EXPECT_NEAR(e.x(), phi, 1e-14);
  EXPECT_NEAR(e.y(), theta, 1e-14);
  EXPECT_NEAR(e.z(), psi, 1e-14);
}

TEST(Quadrotor, Eq5ThrustVectorIsParallelToUPlusG) {
  QuadrotorParams p;
  const Vec3 u(1.0, -2.0, 0.5);
  const ThrustAttitude ta = feedback_linearisation(u, Mat3::Identity(), p);
  const double a = u.z() + p.gravity;
  EXPECT_FALSE(ta.tilt_limited);
  EXPECT_FALSE(ta.thrust_limited);
  EXPECT_NEAR(ta.thrust, p.mass * a, 1e-12);  // level: c_theta c_phi = 1
  EXPECT_NEAR(ta.roll_d, std::atan(2.0 / a), 1e-15);
  EXPECT_NEAR(ta.pitch_d, std::atan(1.0 * std::cos(ta.roll_d) / a), 1e-15);
  // z_B of the desired attitude is along u + g e3, so (2) gives back v' = u once R = R_d.
  const Mat3 Rd = rotation_from_euler(ta.roll_d, ta.pitch_d, 0.0);
  const Vec3 thrust_dir = Rd.col(2);
  const Vec3 want = (u + Vec3(0, 0, p.gravity)).normalized();
  EXPECT_LT(thrust_dir.cross(want).norm(), 1e-14);
  const double F = p.mass * a / (std::cos(ta.roll_d) * std::cos(ta.pitch_d));  // eq. (5) at R_d
  const Vec3 vdot = Vec3(0, 0, -p.gravity) + F / p.mass * thrust_dir;          // eq. (2)
  EXPECT_LT((vdot - u).norm(), 1e-12);
}

TEST(Quadrotor, TiltAndThrustLimits) {
  QuadrotorParams p;
  const ThrustAttitude ta = feedback_linearisation(Vec3(100.0, 0.0, 0.0), Mat3::Identity(), p);
  EXPECT_TRUE(ta.tilt_limited);
  EXPECT_NEAR(ta.pitch_d, p.max_tilt, 1e-12);
  EXPECT_NEAR(ta.roll_d, 0.0, 1e-15);
  const ThrustAttitude up = feedback_linearisation(Vec3(0.0, 0.0, 100.0), Mat3::Identity(), p);
  EXPECT_TRUE(up.thrust_limited);
  EXPECT_DOUBLE_EQ(up.thrust, p.thrust_max);
  const ThrustAttitude fall = feedback_linearisation(Vec3(0.0, 0.0, -50.0), Mat3::Identity(), p);
  EXPECT_GE(fall.thrust, p.thrust_min);
}

TEST(Quadrotor, HoverHoldsAltitude) {
  QuadrotorParams p;
  const Vec3 p0(50.0, 60.0, 20.0);
  Quadrotor q(p, p0);
  for (int k = 0; k < 1000; ++k) q.step(Vec3::Zero(), 0.01);  // 10 s
  EXPECT_LT((q.state().p - p0).norm(), 1e-9);
  EXPECT_LT(q.state().v.norm(), 1e-9);
  EXPECT_LT(tilt_angle(q.state().R), 1e-12);
}

// The outer loop a position controller would use: u = kp (p_ref - p) - kd v (wn = 1 rad/s,
// zeta = 0.9 for the double integrator (6)).
Vec3 pd(const Vec3& ref, const KinematicState& s) { return 1.0 * (ref - s.p) - 1.8 * s.v; }

TEST(Quadrotor, SmallStepTracksTheDoubleIntegrator) {
  // Without active limits, (5) makes the quadrotor behave as (6) up to the attitude loop's lag,
  // tau = 2 zeta / w = 0.072 s: the first command (2.3 m/s^2) is followed about tau late, a
  // velocity deficit of ~2.3 * 0.072 = 0.17 m/s that the outer loop (1 rad/s) turns into a
  // position deviation of a few centimetres. Bound: 5 cm (measured 3.3 cm).
  QuadrotorParams p;
  const Vec3 p0(50, 50, 20), ref = p0 + Vec3(2.0, -1.0, 0.5);
  Quadrotor q(p, p0);
  KinematicState di{p0, Vec3::Zero()};
  double worst = 0.0;
  for (int k = 0; k < 1500; ++k) {
    q.step(pd(ref, q.kinematic()), 0.01);
    di = step_double_integrator(di, pd(ref, di), 0.01);
    worst = std::max(worst, (q.state().p - di.p).norm());
    EXPECT_FALSE(q.last_command().tilt_limited);
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_LT((q.state().p - ref).norm(), 1e-3);
}

TEST(Quadrotor, YawRateTurnsTheHeadingAndLeavesTheTranslationAlone) {
  // Hover while the yaw reference turns at 0.5 rad/s for 2 s: the heading lags it by about the
  // attitude loop's tau = 2 zeta / w = 0.072 s (0.036 rad); R_d e3 does not depend on the yaw
  // in eq. (4)'s order, so the thrust stays vertical and the UAV stays put. Bounds: heading
  // within 0.01 rad of 1 - 0.036, position within 1 mm (measured well below).
  QuadrotorParams p;
  const Vec3 p0(10, 10, 10);
  Quadrotor q(p, p0);
  for (int k = 0; k < 200; ++k) q.step(Vec3::Zero(), 0.01, 0.5);
  EXPECT_NEAR(heading(q.state().R), 1.0 - 0.5 * 2.0 * p.attitude_damping / p.attitude_frequency,
              0.01);
  EXPECT_LT((q.state().p - p0).norm(), 1e-3);
  EXPECT_LT(tilt_angle(q.state().R), 1e-6);
  // Then held: the heading settles on the reference, 1 rad.
  for (int k = 0; k < 200; ++k) q.step(Vec3::Zero(), 0.01, 0.0);
  EXPECT_NEAR(heading(q.state().R), 1.0, 1e-4);
}

TEST(Quadrotor, LargeStepSettlesWithTiltWithinItsLimit) {
  QuadrotorParams p;
  p.max_tilt = 30.0 * M_PI / 180.0;
  const Vec3 p0(20, 20, 10), ref = p0 + Vec3(40.0, -30.0, 8.0);  // first command ~ 50 m/s^2
  Quadrotor q(p, p0);
  bool limited = false;
  for (int k = 0; k < 3000; ++k) {  // 30 s
    q.step(pd(ref, q.kinematic()), 0.01);
    limited = limited || q.last_command().tilt_limited;
  }
  EXPECT_TRUE(limited);
  EXPECT_LT((q.state().p - ref).norm(), 0.05);
  EXPECT_LT(q.state().v.norm(), 0.05);
  // The desired tilt is clamped to max_tilt; the actual one overshoots it by the attitude
  // loop's transient only (zeta = 0.9: under 1 %).
  EXPECT_LE(q.peak_tilt(), p.max_tilt * 1.01);
  EXPECT_GT(q.peak_tilt(), p.max_tilt * 0.95);
}

TEST(Quadrotor, BadParametersNameTheKey) {
  QuadrotorParams p;
  p.thrust_max = 0.5 * p.mass * p.gravity;
  try {
    validate(p, "--quadrotor");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--quadrotor: thrust_max: value '"), std::string::npos)
        << e.what();
  }
  QuadrotorParams t;
  t.max_tilt = 2.0;
  EXPECT_THROW(validate(t, "x"), InputError);
}

}  // namespace
}  // namespace uavinspect
