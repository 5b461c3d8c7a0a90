#pragma once
/// @file dynamics.hpp The double integrator of eq. (6): p' = v, v' = u.
#include "uavinspect/base/types.hpp"

namespace uavinspect {

struct KinematicState {
  Vec3 p = Vec3::Zero();  ///< position [m], earth frame E
  Vec3 v = Vec3::Zero();  ///< velocity [m/s], earth frame E
};

/// Advances eq. (6) by dt with u held constant over the step (zero-order hold). This is the exact
/// solution for a piecewise-constant input: p += v dt + u dt^2 / 2, v += u dt.
KinematicState step_double_integrator(const KinematicState& s, const Vec3& u, double dt);

/// Not in the paper (eq. (6) has no heading): the commanded yaw rate as the autopilot flies it,
/// limited to [-rate_max, rate_max] [rad/s] (a non-finite rate gives 0). The world integrates
/// psi' = r with it under the double integrator, the quadrotor's yaw reference under (1)-(4).
double limit_yaw_rate(double rate, double rate_max);

}  // namespace uavinspect
