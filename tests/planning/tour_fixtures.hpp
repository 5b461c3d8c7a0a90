#pragma once
// A synthetic world for the tour planner at any size, shared by tests/planning/test_tour_large.cpp
// and bench/bench_tour.cpp: Q = [0, W] x [0, W] x [0, 40] with a 20 x 20 x 30 m box standing in
// its middle, and targets on a 3-D grid of spacing 3 m in Q (kept 7 m from the box, 4 m inside
// Q), so every viewpoint is its target and paths between the two sides go round the box.
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "../object/mesh_fixtures.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/planning/routing.hpp"

namespace uavinspect::test {

/// Grid targets, at least `n` of them (the first n in x, y, z order are kept).
inline std::vector<Vec3> grid_targets(std::size_t n, double width, const Vec3& lo_box,
                                      const Vec3& hi_box) {
  std::vector<Vec3> out;
  for (double z = 5.0; z <= 35.0 && out.size() < n; z += 3.0)
    for (double y = 4.0; y <= width - 4.0 && out.size() < n; y += 3.0)
      for (double x = 4.0; x <= width - 4.0 && out.size() < n; x += 3.0) {
        const Vec3 p(x, y, z);
        const Vec3 nearest = p.cwiseMax(lo_box).cwiseMin(hi_box);
        if ((p - nearest).norm() >= 7.0) out.push_back(p);
      }
  return out;
}

/// n targets uniform at random (seeded) in the same part of Q as grid_targets.
inline std::vector<Vec3> random_targets(std::size_t n, double width, const Vec3& lo_box,
                                        const Vec3& hi_box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(4.0, width - 4.0), h(5.0, 35.0);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const Vec3 p(u(rng), u(rng), h(rng));
    if ((p - p.cwiseMax(lo_box).cwiseMin(hi_box)).norm() >= 7.0) out.push_back(p);
  }
  return out;
}

struct TourWorld {
  /// About n targets (exactly n when random): Q's width chosen so that the 11 layers of the grid
  /// hold them; on the grid, or at random with the given seed when seed > 0.
  explicit TourWorld(std::size_t n, unsigned seed = 0)
      : width(std::max(60.0, std::ceil(3.0 * std::sqrt(static_cast<double>(n) / 10.0)) + 20.0)),
        region{Vec3(0, 0, 0), Vec3(width, width, 40)},
        lo_box(0.5 * width - 10.0, 0.5 * width - 10.0, 0.0),
        hi_box(0.5 * width + 10.0, 0.5 * width + 10.0, 30.0),
        surface(box_mesh(lo_box, hi_box)),
        projected(seed > 0 ? random_targets(n, width, lo_box, hi_box, seed)
                           : grid_targets(n, width, lo_box, hi_box)),
        graph(surface, region, projected, RoutingOptions{}) {}
  double width;
  Box region;
  Vec3 lo_box, hi_box;
  SurfaceDistance surface;
  std::vector<Vec3> projected;
  RoutingGraph graph;
  /// N starts along the south edge of Q at 10 m height.
  [[nodiscard]] std::vector<Vec3> starts(std::size_t uavs) const {
    std::vector<Vec3> s;
    for (std::size_t i = 0; i < uavs; ++i)
      s.emplace_back(width * (static_cast<double>(i) + 0.5) / static_cast<double>(uavs), 1.5, 10.0);
    return s;
  }
};

}  // namespace uavinspect::test
