#include "uavinspect/paper/dynamics.hpp"

namespace uavinspect {

KinematicState step_double_integrator(const KinematicState& s, const Vec3& u, double dt) {
  KinematicState next;
  next.p = s.p + dt * s.v + (0.5 * dt * dt) * u;
  next.v = s.v + dt * u;
  return next;
}

}  // namespace uavinspect
