#pragma once
/// @file control.hpp The paper's control law: eqs. (15), (18), (19), (20).
#include <span>

#include "uavinspect/base/types.hpp"
#include "uavinspect/base/variants.hpp"

namespace uavinspect {

/// Below this mass [1 * m^3] the centroid C_V is undefined (an empty or fully inspected cell);
/// the attraction term is then zero in both paper variants (docs/algorithm.md).
inline constexpr double kMinCellMass = 1e-12;

/// eq. (15): u_c = k_p M_V C_V - (k_p M_V p + k_d v)  (kPaperLiteral), or, with the gain
/// normalised by the mass, k_p (C_V - p) - k_d v  (kPaperNormalised and kComplete).
/// When mass <= kMinCellMass the attraction vanishes and u_c = -k_d v.
Vec3 centroidal_control(LawVariant law, double kp, double kd, double mass, const Vec3& centroid,
                        const Vec3& p, const Vec3& v);

/// eqs. (19)-(20): u_o = sum_l mu_o c_il (1/|p - q_l| - 1/d_o) (p - q_l) / |p - q_l|^2 over the
/// points q_l within d_o of p (c_il = 1). The term grows like 1/d^2 as d -> 0; a point closer than
/// `min_distance` is evaluated at min_distance (same direction), and a point at exactly p
/// contributes nothing (no direction). Zero beyond d_o; always points away from the points.
Vec3 obstacle_control(const Vec3& p, std::span<const Vec3> points, double mu_o, double d_o,
                      double min_distance = 1e-3);

}  // namespace uavinspect
