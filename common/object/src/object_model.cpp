// The CGAL-free half of the object model (paper Section III-B): mesh measures, the paper's
// stand-in structure, the target set Q_T = Q_c U Q_kappa with outward normals, and the outward
// projection of the targets (Section V-B, Fig. 2). CGAL-based I/O, reconstruction and distance
// queries live in cgal_mesh_io.cpp, cgal_reconstruction.cpp and cgal_surface_distance.cpp.
#include "uavinspect/object/object_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <sstream>
#include <utility>
#include <vector>

namespace uavinspect {

namespace {

void check_face_indices(const SurfaceMesh& mesh, const char* who) {
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const int v : mesh.faces[f]) {
      if (v < 0 || v >= n) {
        std::ostringstream msg;
        msg << who << ": face " << f << " refers to vertex " << v << "; expected an index in [0, "
            << n << ")";
        throw InputError(msg.str());
      }
    }
  }
}

Vec3 face_cross(const SurfaceMesh& mesh, const std::array<int, 3>& f) {
  const Vec3& a = mesh.vertices[static_cast<std::size_t>(f[0])];
  const Vec3& b = mesh.vertices[static_cast<std::size_t>(f[1])];
  const Vec3& c = mesh.vertices[static_cast<std::size_t>(f[2])];
  return (b - a).cross(c - a);  // length = twice the triangle area
}

}  // namespace

Box SurfaceMesh::bounding_box() const {
  Box box;
  if (vertices.empty()) {
    box.lo = box.hi = Vec3::Zero();
    return box;
  }
  box.lo = box.hi = vertices.front();
  for (const Vec3& v : vertices) {
    box.lo = box.lo.cwiseMin(v);
    box.hi = box.hi.cwiseMax(v);
  }
  return box;
}

double SurfaceMesh::area() const {
  check_face_indices(*this, "SurfaceMesh::area");
  double sum = 0.0;
  for (const auto& f : faces) sum += 0.5 * face_cross(*this, f).norm();
  return sum;
}

namespace {
// Calls f(a, b, uses) once per undirected edge {a, b} (a < b) with the number of faces using
// it; stops early when f returns false. Returns false when it stopped early.
template <class F>
bool for_each_edge(const SurfaceMesh& mesh, F&& f) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const auto& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int a = face[static_cast<std::size_t>(k)];
      const int b = face[static_cast<std::size_t>((k + 1) % 3)];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (!f(edges[i].first, edges[i].second, j - i)) return false;
    i = j;
  }
  return true;
}
}  // namespace

bool SurfaceMesh::is_closed() const {
  if (faces.empty()) return false;
  return for_each_edge(*this, [](int, int, std::size_t uses) { return uses == 2; });
}

InsideRule inside_rule_of(const SurfaceMesh& mesh) {
  if (mesh.faces.empty() || mesh.is_closed()) return InsideRule::kRayParity;
  const Box b = mesh.bounding_box();
  const double tol = 1e-9 * std::max(1.0, b.diameter());
  auto on_ground = [&](int v) {
    return std::abs(mesh.vertices[static_cast<std::size_t>(v)].z() - b.lo.z()) <= tol;
  };
  // Every edge not shared by exactly two faces lies on the ground: the ground closes the mesh.
  const bool open_on_ground_only = for_each_edge(mesh, [&](int a, int c, std::size_t uses) {
    return uses == 2 || (on_ground(a) && on_ground(c));
  });
  return open_on_ground_only ? InsideRule::kGroundParity : InsideRule::kWindingNumber;
}

double SurfaceMesh::signed_volume() const {
  check_face_indices(*this, "SurfaceMesh::signed_volume");
  if (vertices.empty()) return 0.0;
  // Divergence theorem with the apex at the bounding-box centre (better conditioned than the
  // origin for meshes far from it); the sum is independent of the apex for closed meshes.
  const Vec3 o = bounding_box().center();
  double sum = 0.0;
  for (const auto& f : faces) {
    const Vec3 a = vertices[static_cast<std::size_t>(f[0])] - o;
    const Vec3 b = vertices[static_cast<std::size_t>(f[1])] - o;
    const Vec3 c = vertices[static_cast<std::size_t>(f[2])] - o;
    sum += a.dot(b.cross(c));
  }
  return sum / 6.0;
}

SurfaceMesh make_paper_standin(const Box& region) {
  // Paper Section VI-A: a 156 x 78 x 26 m structure in a 180 x 180 x 40 m region, 132 targets.
  constexpr double kLx = 156.0, kLy = 78.0, kLz = 26.0;
  constexpr int kNx = 9, kNy = 2;  // roof grid: 9 x 2 quads
  const Vec3 size = region.size();
  if (size.x() < kLx || size.y() < kLy || size.z() < kLz) {
    std::ostringstream msg;
    msg << "make_paper_standin: region of size " << size.x() << " x " << size.y() << " x "
        << size.z() << " m cannot hold the 156 x 78 x 26 m stand-in; expected a region at least "
        << "that large";
    throw InputError(msg.str());
  }
  const Vec3 c = region.center();
  const double x0 = c.x() - 0.5 * kLx, y0 = c.y() - 0.5 * kLy;
  const double z0 = region.lo.z(), z1 = z0 + kLz;
  auto gx = [&](int i) { return x0 + kLx * i / kNx; };
  auto gy = [&](int j) { return y0 + kLy * j / kNy; };

  // Perimeter of the roof grid, counter-clockwise seen from above, as (i, j) grid indices.
  std::vector<std::pair<int, int>> ring;
  for (int i = 0; i <= kNx; ++i) ring.emplace_back(i, 0);
  for (int j = 1; j <= kNy; ++j) ring.emplace_back(kNx, j);
  for (int i = kNx - 1; i >= 0; --i) ring.emplace_back(i, kNy);
  for (int j = kNy - 1; j >= 1; --j) ring.emplace_back(0, j);
  const int nring = static_cast<int>(ring.size());  // 2 (9 + 2) = 22

  SurfaceMesh mesh;
  // Vertices 0 .. 21: the ground ring; then the (kNx+1)(kNy+1) = 30 roof grid vertices, row-major.
  for (const auto& [i, j] : ring) mesh.vertices.emplace_back(gx(i), gy(j), z0);
  const int roof0 = nring;
  auto roof = [&](int i, int j) { return roof0 + j * (kNx + 1) + i; };
  for (int j = 0; j <= kNy; ++j)
    for (int i = 0; i <= kNx; ++i) mesh.vertices.emplace_back(gx(i), gy(j), z1);

  // Walls: one quad per ring segment. The ring runs counter-clockwise seen from above, so
  // (t x e_z) points outward for the travel direction t, and (g_k, g_k+1, r_k+1) is outward.
  for (int k = 0; k < nring; ++k) {
    const int kn = (k + 1) % nring;
    const int g0 = k, g1 = kn;
    const int r0 =
        roof(ring[static_cast<std::size_t>(k)].first, ring[static_cast<std::size_t>(k)].second);
    const int r1 =
        roof(ring[static_cast<std::size_t>(kn)].first, ring[static_cast<std::size_t>(kn)].second);
    mesh.faces.push_back({g0, g1, r1});
    mesh.faces.push_back({g0, r1, r0});
  }
  // Roof: quads counter-clockwise seen from above (normal +z).
  for (int j = 0; j < kNy; ++j) {
    for (int i = 0; i < kNx; ++i) {
      const int a = roof(i, j), b = roof(i + 1, j), cc = roof(i + 1, j + 1), d = roof(i, j + 1);
      mesh.faces.push_back({a, b, cc});
      mesh.faces.push_back({a, cc, d});
    }
  }
  return mesh;
}

TargetSet make_targets(const SurfaceMesh& mesh) {
  check_face_indices(mesh, "make_targets");
  const std::size_t nv = mesh.vertices.size();
  const std::size_t nf = mesh.faces.size();
  TargetSet t;
  t.vertex_count = nv;
  t.points.reserve(nv + nf);
  t.normals.reserve(nv + nf);
  t.facets.reserve(nf);

  // Q_T = Q_c U Q_kappa (Section III-B): vertices first, then facet centres. "Outward" is the
  // side the faces' counter-clockwise orientation points to; load_mesh orients closed meshes
  // outward, and open meshes keep the orientation they were given.
  std::vector<Vec3> face_normal(nf);
  std::vector<Vec3> vertex_sum(nv, Vec3::Zero());
  std::vector<double> best_area(nv, -1.0);
  std::vector<Vec3> best_normal(nv, Vec3::Zero());
  for (std::size_t f = 0; f < nf; ++f) {
    const Vec3 cr = face_cross(mesh, mesh.faces[f]);
    const double len = cr.norm();
    if (!(len > 0.0)) {
      std::ostringstream msg;
      msg << "make_targets: facet " << f << " has zero area; expected non-degenerate triangles";
      throw InputError(msg.str());
    }
    face_normal[f] = cr / len;
    for (const int v : mesh.faces[f]) {
      const auto vi = static_cast<std::size_t>(v);
      vertex_sum[vi] += cr;  // |cr| = 2 area: area-weighted sum of unit normals
      if (len > best_area[vi]) {
        best_area[vi] = len;
        best_normal[vi] = face_normal[f];
      }
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (best_area[v] < 0.0) {
      std::ostringstream msg;
      msg << "make_targets: vertex " << v << " belongs to no facet; expected every vertex to be "
          << "used by a facet (it has no outward direction)";
      throw InputError(msg.str());
    }
    const double len = vertex_sum[v].norm();
    t.points.push_back(mesh.vertices[v]);
    // Normals that cancel (e.g. a vertex on a folded sheet) fall back to the largest face.
    t.normals.push_back(len > 1e-12 * best_area[v] ? Vec3(vertex_sum[v] / len) : best_normal[v]);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& fc = mesh.faces[f];
    t.points.push_back((mesh.vertices[static_cast<std::size_t>(fc[0])] +
                        mesh.vertices[static_cast<std::size_t>(fc[1])] +
                        mesh.vertices[static_cast<std::size_t>(fc[2])]) /
                       3.0);
    t.normals.push_back(face_normal[f]);
    t.facets.push_back({fc[0], fc[1], fc[2], static_cast<int>(nv + f)});
  }
  return t;
}

std::vector<Vec3> project_targets(const TargetSet& targets, double offset) {
  if (targets.normals.size() != targets.points.size()) {
    std::ostringstream msg;
    msg << "project_targets: " << targets.points.size() << " targets but " << targets.normals.size()
        << " normals; expected one normal per target";
    throw InputError(msg.str());
  }
  std::vector<Vec3> out;
  out.reserve(targets.points.size());
  for (std::size_t l = 0; l < targets.points.size(); ++l)
    out.push_back(targets.points[l] + offset * targets.normals[l]);  // Fig. 2: qbar = q + d n
  return out;
}

}  // namespace uavinspect
