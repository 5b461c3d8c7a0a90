#pragma once
// Small meshes with known geometry, shared by the object-model and surface-distance tests.
#include <array>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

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

}  // namespace uavinspect::test
