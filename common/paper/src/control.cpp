#include "uavinspect/paper/control.hpp"

#include <algorithm>

namespace uavinspect {

Vec3 centroidal_control(LawVariant law, double kp, double kd, double mass, const Vec3& centroid,
                        const Vec3& p, const Vec3& v) {
  if (!(mass > kMinCellMass)) return -kd * v;
  if (law == LawVariant::kPaperLiteral) {
    return kp * mass * centroid - (kp * mass * p + kd * v);  // eq. (15) as written
  }
  return kp * (centroid - p) - kd * v;  // eq. (15) with k_p M_V replaced by k_p
}

Vec3 obstacle_control(const Vec3& p, std::span<const Vec3> points, double mu_o, double d_o,
                      double min_distance) {
  Vec3 u = Vec3::Zero();
  const double d_o2 = d_o * d_o;
  for (const Vec3& q : points) {
    const Vec3 diff = p - q;
    const double d2 = diff.squaredNorm();
    if (d2 > d_o2 || d2 == 0.0) continue;  // eq. (20): c_il = 0 beyond d_o
    const double d = std::max(std::sqrt(d2), min_distance);
    const Vec3 dir = diff / std::sqrt(d2);
    u += mu_o * (1.0 / d - 1.0 / d_o) * dir / d;  // eq. (19): (p - q)/|p - q|^2 = dir / d
  }
  return u;
}

}  // namespace uavinspect
