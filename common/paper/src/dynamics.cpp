#include "uavinspect/paper/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace uavinspect {

KinematicState step_double_integrator(const KinematicState& s, const Vec3& u, double dt) {
  KinematicState next;
  next.p = s.p + dt * s.v + (0.5 * dt * dt) * u;
  next.v = s.v + dt * u;
  return next;
}

double limit_yaw_rate(double rate, double rate_max) {
  if (!std::isfinite(rate)) return 0.0;
  return std::clamp(rate, -rate_max, rate_max);
}

}  // namespace uavinspect
