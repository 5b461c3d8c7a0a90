// The UAVs' start positions: the config's explicit list, checked, or a seeded random placement
// (docs/config.md, "uavs").
#include <algorithm>
#include <random>

#include "uavinspect/config/text.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {
constexpr int kRandomAttemptsPerUav = 10'000;
}  // namespace

using text::fail;
using text::fmt;
using text::index_key;

std::vector<Vec3> resolve_start_positions(const ScenarioConfig& config,
                                          const SurfaceDistance& surface) {
  const StartConfig& st = config.start;
  const std::string& src = config.source;
  if (config.uav_count < 1 || config.uav_count > kMaxUavs) {
    fail(src, "uavs.count", std::to_string(config.uav_count),
         "an integer in [1, " + std::to_string(kMaxUavs) + "]");
  }
  const auto n = static_cast<std::size_t>(config.uav_count);
  if (!st.random) {
    if (st.positions.size() != n) {
      fail(src, "uavs.count", std::to_string(config.uav_count),
           std::to_string(st.positions.size()) + " (the number of points in uavs.start)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = st.positions[i];
      const std::string key = index_key("uavs.start", i);
      if (!config.region.contains(p))
        fail(src, key, fmt(p), "a point inside region Q " + fmt(config.region));
      if (surface.inside(p))
        fail(src, key, fmt(p), "a point outside the object (it is inside the solid)");
      const double d = surface.distance(p);
      if (d < config.clearance_margin) {
        fail(src, key, fmt(p),
             "a point at least " + fmt(config.clearance_margin) +
                 " m from the object's surface (limits.clearance_margin); it is " + fmt(d) +
                 " m away");
      }
      for (std::size_t j = 0; j < i; ++j) {
        const double dij = (p - st.positions[j]).norm();
        if (dij < st.min_separation) {
          fail(src, key, fmt(p),
               "a point at least " + fmt(st.min_separation) + " m from " +
                   index_key("uavs.start", j) + " " + fmt(st.positions[j]) + "; it is " + fmt(dij) +
                   " m away");
        }
      }
    }
    return st.positions;
  }

  // Seeded rejection sampling in random_box (within Q). The uniform variate is built from the top
  // 53 bits of each 64-bit draw, so the sequence is the same on every platform; x, y, z are drawn
  // in that order.
  Box box;
  box.lo = st.random_box.lo.cwiseMax(config.region.lo);
  box.hi = st.random_box.hi.cwiseMin(config.region.hi);
  std::mt19937_64 rng(st.seed);
  const auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double surface_min = std::max(config.clearance_margin, st.min_separation);
  std::vector<Vec3> out;
  out.reserve(n);
  const long max_attempts = static_cast<long>(kRandomAttemptsPerUav) * static_cast<long>(n);
  long attempts = 0;
  while (out.size() < n && attempts < max_attempts) {
    ++attempts;
    Vec3 p;
    for (Eigen::Index k = 0; k < 3; ++k) p[k] = box.lo[k] + uniform() * (box.hi[k] - box.lo[k]);
    const bool crowded = std::any_of(
        out.begin(), out.end(), [&](const Vec3& q) { return (p - q).norm() < st.min_separation; });
    if (crowded || surface.distance(p) < surface_min || surface.inside(p)) continue;
    out.push_back(p);
  }
  if (out.size() < n) {
    fail(src, "uavs.random",
         "{seed: " + std::to_string(st.seed) + ", box: " + fmt(st.random_box) +
             ", min_separation: " + fmt(st.min_separation) + "}",
         "a box with room for " + std::to_string(n) + " UAVs at least " + fmt(st.min_separation) +
             " m apart and " + fmt(surface_min) + " m from the object; placed " +
             std::to_string(out.size()) + " in " + std::to_string(attempts) + " attempts");
  }
  return out;
}

}  // namespace uavinspect
