#pragma once
/// @file box.hpp The inspection region Q: an axis-aligned box (paper Section VI-A: 180x180x40 m).
#include "uavinspect/base/types.hpp"

namespace uavinspect {

struct Box {
  Vec3 lo{0, 0, 0};
  Vec3 hi{180, 180, 40};

  [[nodiscard]] Vec3 size() const { return hi - lo; }
  [[nodiscard]] Vec3 center() const { return 0.5 * (lo + hi); }
  [[nodiscard]] double volume() const {
    const Vec3 s = size();
    return s.x() * s.y() * s.z();
  }
  [[nodiscard]] double diameter() const { return size().norm(); }
  /// True when x lies in the closed box grown by tol on every side.
  [[nodiscard]] bool contains(const Vec3& x, double tol = 0.0) const {
    return (x.array() >= lo.array() - tol).all() && (x.array() <= hi.array() + tol).all();
  }
  /// Closest point of the box to x.
  [[nodiscard]] Vec3 clamp(const Vec3& x) const { return x.cwiseMax(lo).cwiseMin(hi); }
};

}  // namespace uavinspect
