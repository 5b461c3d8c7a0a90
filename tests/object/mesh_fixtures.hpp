#pragma once
// Small meshes with known geometry, shared by the object-model and surface-distance tests.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect::test {

// Outward tetrahedron O, O + a x, O + b y, O + c z with awkward coordinates.
inline SurfaceMesh tetrahedron() {
  const Vec3 o(0.1234567, -2.5, 7.75);
  SurfaceMesh m;
  m.vertices = {o, o + Vec3(1.25, 0, 0), o + Vec3(0, 2.5, 0), o + Vec3(0, 0, 3.75)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

// Closed box [lo, hi] as 12 triangles, each quad turned so that it faces away from the centre.
inline SurfaceMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  SurfaceMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        m.vertices.emplace_back(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z());
  auto id = [](int i, int j, int k) { return i + 2 * j + 4 * k; };
  const std::vector<std::array<int, 4>> quads = {
      {id(0, 0, 0), id(0, 1, 0), id(0, 1, 1), id(0, 0, 1)},
      {id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1)},
      {id(0, 0, 0), id(1, 0, 0), id(1, 0, 1), id(0, 0, 1)},
      {id(0, 1, 0), id(1, 1, 0), id(1, 1, 1), id(0, 1, 1)},
      {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0)},
      {id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)}};
  const Vec3 c = 0.5 * (lo + hi);
  for (auto q : quads) {
    const Vec3& a = m.vertices[q[0]];
    const Vec3 n = (m.vertices[q[1]] - a).cross(m.vertices[q[2]] - a);
    if (n.dot(a - c) < 0) std::swap(q[1], q[3]);
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// UV sphere of radius r about c (outward, counter-clockwise seen from outside) with `rings` x
// `segments` quads; quads for which `drop(ring, segment)` is true are left out (holes).
template <class Drop>
inline SurfaceMesh sphere(const Vec3& c, double r, int rings, int segments, Drop drop) {
  SurfaceMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double th = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / segments;
      m.vertices.push_back(
          c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  const auto id = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      if (drop(i, j)) continue;
      if (i > 0) m.faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      if (i + 1 < rings) m.faces.push_back({id(i, j + 1), id(i + 1, j), id(i + 1, j + 1)});
    }
  return m;
}

inline void append(SurfaceMesh& to, const SurfaceMesh& m) {
  const int base = static_cast<int>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), m.vertices.begin(), m.vertices.end());
  for (const auto& f : m.faces) to.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

// A sphere with three holes of different sizes (a cap, a side window, a slot) and a second,
// smaller sphere with one hole inside its bounding box's reach: ~12k triangles by default.
inline SurfaceMesh holey_spheres(int rings = 60, int segments = 100) {
  // The holes stay at the same places for any resolution (in units of the default's quads).
  const double ri = rings / 60.0, sj = segments / 100.0;
  SurfaceMesh m = sphere(Vec3(0, 0, 0), 10.0, rings, segments, [=](int i, int j) {
    const double a = i / ri, b = j / sj;
    return a < 6 || (a > 25 && a < 35 && b > 10 && b < 22) ||
           (a > 40 && a < 43 && b > 50 && b < 80);
  });
  append(m, sphere(Vec3(14, 3, -2), 3.0, 20, 30, [](int i, int j) { return i > 14 && j < 8; }));
  return m;
}

}  // namespace uavinspect::test
