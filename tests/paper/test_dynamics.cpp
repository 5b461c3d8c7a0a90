#include <gtest/gtest.h>

#include <cmath>

#include "uavinspect/paper/dynamics.hpp"

namespace uavinspect {
namespace {

TEST(DoubleIntegrator, ExactForConstantInput) {
  // p(t) = p0 + v0 t + u t^2/2, v(t) = v0 + u t (eq. (6)); 1000 steps of 1 ms vs the closed form.
  KinematicState s{Vec3(1, 2, 3), Vec3(-1, 0.5, 2)};
  const Vec3 u(0.3, -9.81, 1.5);
  const double dt = 1e-3;
  for (int k = 0; k < 1000; ++k) s = step_double_integrator(s, u, dt);
  const double t = 1.0;
  const Vec3 p = Vec3(1, 2, 3) + Vec3(-1, 0.5, 2) * t + 0.5 * u * t * t;
  EXPECT_LT((s.p - p).norm(), 1e-12);
  EXPECT_LT((s.v - (Vec3(-1, 0.5, 2) + u * t)).norm(), 1e-12);
}

TEST(DoubleIntegrator, ExactForPiecewiseConstantInput) {
  // u = +a for 0.37 s then -a for 0.5 s: closed form by hand, stepped with dt = 0.01 s where the
  // switch falls inside a step is avoided (0.37 = 37 dt).
  const Vec3 a(2, -1, 0.5);
  KinematicState s;
  const double dt = 0.01;
  for (int k = 0; k < 37; ++k) s = step_double_integrator(s, a, dt);
  for (int k = 0; k < 50; ++k) s = step_double_integrator(s, -a, dt);
  const double t1 = 0.37, t2 = 0.5;
  const Vec3 v1 = a * t1, p1 = 0.5 * a * t1 * t1;
  const Vec3 p2 = p1 + v1 * t2 - 0.5 * a * t2 * t2, v2 = v1 - a * t2;
  EXPECT_LT((s.p - p2).norm(), 1e-12);
  EXPECT_LT((s.v - v2).norm(), 1e-12);
}

TEST(DoubleIntegrator, ClosedLoopPDConvergesToTheExactSolution) {
  // u = -kp p - kd v sampled with a zero-order hold converges to the continuous solution as dt->0
  // at first order: halving dt halves the error (ratio within 10 %).
  const double kp = 0.32, kd = 0.86, T = 5.0;
  // Continuous solution of x'' + kd x' + kp x = 0, x(0) = 1, x'(0) = 0 (underdamped).
  const double wn = std::sqrt(kp), zeta = kd / (2 * wn), wd = wn * std::sqrt(1 - zeta * zeta);
  const double exact =
      std::exp(-zeta * wn * T) * (std::cos(wd * T) + zeta * wn / wd * std::sin(wd * T));
  double prev_err = 0.0;
  for (double dt : {0.01, 0.005, 0.0025}) {
    KinematicState s{Vec3(1, 0, 0), Vec3::Zero()};
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int k = 0; k < steps; ++k) s = step_double_integrator(s, -kp * s.p - kd * s.v, dt);
    const double err = std::abs(s.p.x() - exact);
    EXPECT_LT(err, 0.01 * dt / 0.01);
    if (prev_err > 0) {
      EXPECT_NEAR(prev_err / err, 2.0, 0.2);
    }
    prev_err = err;
  }
}

}  // namespace
}  // namespace uavinspect
