// Outward orientation per connected piece (docs/algorithm.md, "Orientation")
// and the independent check of the target normals. CGAL-free: the ray queries are
// SurfaceDistance's (cgal_surface_distance.cpp).
#include "uavinspect/object/orientation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace uavinspect {
namespace {

/// The connected pieces: faces joined by edges that have exactly two faces.
struct Pieces {
  std::vector<std::vector<std::size_t>> faces;  ///< per piece, in face order
  std::vector<bool> closed;
};

std::size_t root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

Pieces connected_pieces(const SurfaceMesh& mesh) {
  const std::size_t nf = mesh.faces.size();
  struct Edge {
    int a, b;
    std::size_t face;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][static_cast<std::size_t>(k)];
      const int b = mesh.faces[f][static_cast<std::size_t>((k + 1) % 3)];
      edges.push_back({std::min(a, b), std::max(a, b), f});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.face < y.face;
  });
  std::vector<std::size_t> parent(nf);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::vector<bool> open_face(nf, false);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 2) {
      const std::size_t r1 = root(parent, edges[i].face), r2 = root(parent, edges[i + 1].face);
      if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
    } else {
      for (std::size_t k = i; k < j; ++k) open_face[edges[k].face] = true;
    }
    i = j;
  }
  Pieces p;
  std::vector<std::size_t> index(nf, std::numeric_limits<std::size_t>::max());
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t r = root(parent, f);
    if (index[r] == std::numeric_limits<std::size_t>::max()) {
      index[r] = p.faces.size();
      p.faces.emplace_back();
      p.closed.push_back(true);
    }
    p.faces[index[r]].push_back(f);
    if (open_face[f]) p.closed[index[r]] = false;
  }
  return p;
}

struct Tri {
  Vec3 a, b, c;
  [[nodiscard]] Vec3 vector_area() const { return 0.5 * (b - a).cross(c - a); }
};
Tri tri(const SurfaceMesh& m, std::size_t f) {
  const auto& t = m.faces[f];
  return {m.vertices[static_cast<std::size_t>(t[0])], m.vertices[static_cast<std::size_t>(t[1])],
          m.vertices[static_cast<std::size_t>(t[2])]};
}

/// Directions on the unit sphere (a Fibonacci lattice: nearly uniform, none along an axis);
/// only those with z > 0.1 for an airborne scan.
std::vector<Vec3> directions(bool from_above) {
  constexpr int kCount = 64;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> out;
  for (int k = 0; k < kCount; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kCount;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * k + 0.1;
    if (from_above && z <= 0.1) continue;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

/// Where the ray from s along d leaves Q, and whether through its floor; nothing (t <= 0) when
/// s is not inside.
struct Exit {
  double t = 0.0;
  bool floor = false;
};
Exit box_exit(const Box& q, const Vec3& s, const Vec3& d) {
  Exit e{std::numeric_limits<double>::infinity(), false};
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    const double t = ((d[i] > 0.0 ? q.hi[i] : q.lo[i]) - s[i]) / d[i];
    if (t < e.t) e = {t, i == 2 && d[i] < 0.0};
  }
  return e;
}

constexpr std::size_t kSamplesPerPiece = 1000;
constexpr double kMinCosine = 0.2;

/// Rays from (a sample of) the piece's faces: those that reach Q's walls or ceiling without
/// meeting the surface come from outside; each adds its face's area times |cos| to the side it
/// left from.
void visibility(const SurfaceMesh& mesh, const std::vector<std::size_t>& faces,
                const SurfaceDistance& surface, const OrientationOptions& o,
                const std::vector<Vec3>& dirs, double& outward, double& inward) {
  outward = inward = 0.0;
  const std::size_t stride = (faces.size() + kSamplesPerPiece - 1) / kSamplesPerPiece;
  for (std::size_t i = 0; i < faces.size(); i += stride) {
    const Tri t = tri(mesh, faces[i]);
    const Vec3 va = t.vector_area();
    const double area = va.norm();
    if (!(area > 0.0)) continue;
    const Vec3 n = va / area;
    const Vec3 c = (t.a + t.b + t.c) / 3.0;
    const double edge = std::max({(t.b - t.a).norm(), (t.c - t.b).norm(), (t.a - t.c).norm()});
    for (const Vec3& d : dirs) {
      const double cosv = n.dot(d);
      if (std::abs(cosv) < kMinCosine) continue;
      const Vec3 s = c + 1e-3 * edge * d;
      const Exit e = box_exit(o.region, s, d);
      if (e.floor || !(e.t > 0.0) || !std::isfinite(e.t)) continue;
      if (surface.segment_meets(s, s + e.t * d)) continue;
      (cosv > 0.0 ? outward : inward) += area * std::abs(cosv);
    }
  }
}

/// The file's normals agreeing (outward) or not (inward) with the faces, by area.
void normal_agreement(const SurfaceMesh& mesh, const std::vector<std::size_t>& faces,
                      const std::vector<Vec3>& normals, double& outward, double& inward) {
  outward = inward = 0.0;
  for (const std::size_t f : faces) {
    Vec3 m = Vec3::Zero();
    for (const int v : mesh.faces[f]) m += normals[static_cast<std::size_t>(v)];
    const Vec3 va = tri(mesh, f).vector_area();
    const double agree = va.dot(m);
    if (agree > 0.0) outward += va.norm();
    if (agree < 0.0) inward += va.norm();
  }
}

bool decisive(double a, double b, double ratio) { return a > 0.0 && a >= ratio * b; }

/// Decides one piece (fills method, flipped and the evidence).
void decide(const SurfaceMesh& mesh, const std::vector<std::size_t>& faces,
            const SurfaceDistance* surface, const OrientationOptions& o,
            const std::vector<Vec3>& dirs, PieceOrientation& p) {
  const double r = o.decisive_ratio;
  if (p.closed) {
    const Vec3 origin = mesh.vertices[static_cast<std::size_t>(mesh.faces[faces.front()][0])];
    double vol6 = 0.0;
    for (const std::size_t f : faces) {
      const Tri t = tri(mesh, f);
      vol6 += (t.a - origin).dot((t.b - origin).cross(t.c - origin));
    }
    p.outward = std::max(vol6, 0.0);
    p.inward = std::max(-vol6, 0.0);
    p.method = vol6 != 0.0 ? PieceMethod::kVolume : PieceMethod::kUndecided;
    p.flipped = vol6 < 0.0;
    return;
  }
  if (!o.vertex_normals.empty()) {
    normal_agreement(mesh, faces, o.vertex_normals, p.outward, p.inward);
    if (decisive(p.outward, p.inward, r) || decisive(p.inward, p.outward, r)) {
      p.method = PieceMethod::kFileNormals;
      p.flipped = p.inward > p.outward;
      return;
    }
  }
  visibility(mesh, faces, *surface, o, dirs, p.outward, p.inward);
  const bool out = decisive(p.outward, p.inward, r), in = decisive(p.inward, p.outward, r);
  if (o.keep_open_faces) {
    p.method = PieceMethod::kFileFaces;
    p.disputed = in;
    return;
  }
  p.method = out || in ? PieceMethod::kVisibility : PieceMethod::kUndecided;
  p.flipped = in;
}

std::string fmt_box(const Box& b) {
  std::ostringstream s;
  s.precision(6);
  s << "{min: [" << b.lo.x() << ", " << b.lo.y() << ", " << b.lo.z() << "], max: [" << b.hi.x()
    << ", " << b.hi.y() << ", " << b.hi.z() << "]}";
  return s.str();
}

}  // namespace

const char* to_string(PieceMethod m) {
  switch (m) {
    case PieceMethod::kVolume:
      return "volume";
    case PieceMethod::kFileNormals:
      return "file normals";
    case PieceMethod::kVisibility:
      return "visibility";
    case PieceMethod::kFileFaces:
      return "file faces";
    case PieceMethod::kUndecided:
      break;
  }
  return "undecided";
}

namespace {
/// Removes the undecided pieces of at most `fraction` of the surface's area from `mesh`.
void drop_small_undecided(SurfaceMesh& mesh, const Pieces& pieces, double fraction,
                          OrientationReport& report) {
  if (fraction <= 0.0) return;
  double total = 0.0;
  for (const PieceOrientation& p : report.pieces) total += p.area;
  std::vector<bool> drop(mesh.faces.size(), false);
  for (std::size_t i = 0; i < report.pieces.size(); ++i) {
    PieceOrientation& p = report.pieces[i];
    if (p.method != PieceMethod::kUndecided || p.area > fraction * total) continue;
    p.dropped = true;
    report.dropped_faces += pieces.faces[i].size();
    for (const std::size_t f : pieces.faces[i]) drop[f] = true;
  }
  if (report.dropped_faces == 0) return;
  std::size_t kept = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!drop[f]) mesh.faces[kept++] = mesh.faces[f];
  }
  mesh.faces.resize(kept);
  // Vertices only the removed faces used go too (every vertex of a mesh is a target's).
  std::vector<int> index(mesh.vertices.size(), -1);
  std::vector<Vec3> vertices;
  for (auto& face : mesh.faces) {
    for (int& v : face) {
      int& i = index[static_cast<std::size_t>(v)];
      if (i < 0) {
        i = static_cast<int>(vertices.size());
        vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
      }
      v = i;
    }
  }
  mesh.vertices = std::move(vertices);
}
}  // namespace

OrientationReport orient_outward(SurfaceMesh& mesh, const OrientationOptions& options) {
  OrientationReport report;
  if (mesh.faces.empty()) return report;
  const Pieces pieces = connected_pieces(mesh);
  const bool any_open =
      std::find(pieces.closed.begin(), pieces.closed.end(), false) != pieces.closed.end();
  std::unique_ptr<SurfaceDistance> surface;
  if (any_open) surface = std::make_unique<SurfaceDistance>(mesh);
  const std::vector<Vec3> dirs = directions(options.from_above);
  for (std::size_t i = 0; i < pieces.faces.size(); ++i) {
    const std::vector<std::size_t>& faces = pieces.faces[i];
    PieceOrientation p;
    p.faces = faces.size();
    p.closed = pieces.closed[i];
    Vec3 lo = mesh.vertices[static_cast<std::size_t>(mesh.faces[faces.front()][0])], hi = lo;
    for (const std::size_t f : faces) {
      const Tri t = tri(mesh, f);
      p.area += t.vector_area().norm();
      for (const Vec3* v : {&t.a, &t.b, &t.c}) {
        lo = lo.cwiseMin(*v);
        hi = hi.cwiseMax(*v);
      }
    }
    p.bounds = Box{lo, hi};
    decide(mesh, faces, surface.get(), options, dirs, p);
    report.pieces.push_back(p);
  }
  for (std::size_t i = 0; i < pieces.faces.size(); ++i) {
    if (!report.pieces[i].flipped) continue;
    for (const std::size_t f : pieces.faces[i]) std::swap(mesh.faces[f][1], mesh.faces[f][2]);
    report.flipped_faces += pieces.faces[i].size();
  }
  drop_small_undecided(mesh, pieces, options.drop_undecided_below, report);
  return report;
}

std::vector<std::size_t> OrientationReport::undecided() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].method == PieceMethod::kUndecided && !pieces[i].dropped) out.push_back(i);
  }
  return out;
}

std::vector<std::size_t> OrientationReport::dropped() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].dropped) out.push_back(i);
  }
  return out;
}

std::vector<std::size_t> OrientationReport::disputed() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].disputed) out.push_back(i);
  }
  return out;
}

std::string OrientationReport::summary() const {
  std::size_t by[5] = {0, 0, 0, 0, 0};
  for (const PieceOrientation& p : pieces) ++by[static_cast<int>(p.method)];
  std::ostringstream s;
  s << pieces.size() << " pieces (";
  bool first = true;
  for (int m = 0; m < 5; ++m) {
    if (by[m] == 0) continue;
    s << (first ? "" : ", ") << by[m] << " by " << to_string(static_cast<PieceMethod>(m));
    first = false;
  }
  s << "), " << flipped_faces << " faces flipped";
  if (const auto d = dropped(); !d.empty()) {
    s << "; removed " << d.size() << " small piece(s) whose side could not be told ("
      << dropped_faces << " faces): " << describe(d);
  }
  if (const auto d = disputed(); !d.empty()) {
    s << "; visibility disputes the file's faces of " << describe(d);
  }
  return s.str();
}

std::string OrientationReport::describe(const std::vector<std::size_t>& which,
                                        std::size_t max_named) const {
  std::ostringstream s;
  s.precision(4);
  for (std::size_t k = 0; k < which.size() && k < max_named; ++k) {
    const PieceOrientation& p = pieces[which[k]];
    s << (k == 0 ? "" : "; ") << "piece " << which[k] << " (" << p.faces << " faces, " << p.area
      << " m^2, bounding box " << fmt_box(p.bounds) << ": outward " << p.outward << ", inward "
      << p.inward << ")";
  }
  if (which.size() > max_named) s << "; and " << which.size() - max_named << " more";
  return s.str();
}

std::vector<Vec3> vertex_normals_from_cloud(const SurfaceMesh& mesh, const PointCloud& cloud) {
  std::vector<Vec3> out(mesh.vertices.size(), Vec3::Zero());
  if (cloud.normals.size() != cloud.points.size()) return out;
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ULL ^ (k.y + 0x7F4A7C15ULL) * 31 ^
                                      k.z * 0xC2B2AE3D27D4EB4FULL);
    }
  };
  const auto key = [](const Vec3& p) {
    Key k{};
    std::memcpy(&k.x, &p.x(), 8);
    std::memcpy(&k.y, &p.y(), 8);
    std::memcpy(&k.z, &p.z(), 8);
    return k;
  };
  std::unordered_map<Key, std::size_t, Hash> at;
  at.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) at.try_emplace(key(cloud.points[i]), i);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto it = at.find(key(mesh.vertices[v]));
    if (it != at.end()) out[v] = cloud.normals[it->second];
  }
  return out;
}

NormalsCheck check_normals(const TargetSet& targets, const std::vector<Vec3>& projected,
                           const SurfaceDistance& solid, double probe) {
  NormalsCheck c;
  c.targets = targets.size();
  c.probe = probe;
  for (std::size_t l = 0; l < targets.size(); ++l) {
    if (solid.inside(targets.points[l] + probe * targets.normals[l])) ++c.inward;
    if (l < projected.size() && solid.inside(projected[l])) ++c.projected_inside;
  }
  return c;
}

double normals_probe(const SurfaceMesh& mesh) { return 1e-3 * mesh.bounding_box().diameter(); }

}  // namespace uavinspect
