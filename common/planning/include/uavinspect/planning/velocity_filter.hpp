#pragma once
/// @file velocity_filter.hpp The complete law's safety filter as pure functions: velocity
/// half-spaces, the exact nearest velocity inside them (a small QP solved by active sets), braking
/// envelopes and the vehicle's limits. CompleteLaw (complete_law.hpp) builds the constraints;
/// docs/algorithm.md ("Velocity safety filter", "Limits") says why each exists.
#include <span>

#include "uavinspect/base/types.hpp"

namespace uavinspect {

/// A half-space of velocities: normal . v >= bound [m/s]; `hard` for surface and Q constraints,
/// soft for inter-UAV ones, which are dropped one by one (smallest `share` first) when the set
/// has no solution.
struct VelocityConstraint {
  Vec3 normal = Vec3::UnitX();  ///< unit
  double bound = 0.0;
  bool hard = true;
  double share = 1.0;  ///< soft constraints: this UAV's share of the pair's correction, (0, 1]
};

/// The velocity nearest `desired` (Euclidean) that satisfies every constraint: exact, by
/// enumerating active sets of up to three constraints. If the set is empty, soft constraints
/// are dropped (smallest share first) until it is not; if the hard ones alone have no solution,
/// the candidate with the smallest worst violation is returned. *feasible is false whenever a
/// constraint had to be given up. The result is finally scaled to |v| <= v_max (which keeps
/// every constraint with bound <= 0).
Vec3 project_velocity(const Vec3& desired, std::span<const VelocityConstraint> constraints,
                      double v_max, bool* feasible = nullptr);

/// Braking envelope: the largest approach speed [m/s] from which a deceleration `decel` stops
/// within `room` metres, sqrt(2 decel room); for room < 0 (inside the buffer) the negative of
/// the required escape speed, min(2, 2 |room|).
double approach_limit(double room, double decel);

/// The largest violation max(bound - normal . v, 0) of `v` over `cs` [m/s].
double worst_violation(const Vec3& v, std::span<const VelocityConstraint> cs);

/// Limits a command to what the vehicle can do: |u| <= a_max, and no acceleration that would
/// take |v| above v_max within one step.
Vec3 limit_command(const Vec3& u, const Vec3& v, double v_max, double a_max, double dt);

}  // namespace uavinspect
