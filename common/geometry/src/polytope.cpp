// Convex polytope cut from a box by planes: a hand-written clipper (Eigen only, no CGAL).
//
// clip_into() classifies every vertex against the plane with a tolerance (outside / on / inside),
// clips each face polygon (Sutherland-Hodgman, one new vertex per crossing edge, shared by the
// two faces of that edge), and closes the hole with a cap face whose boundary is chained from the
// clipped faces' on-plane edges (so the cap matches its neighbours edge for edge, and the result
// stays a closed, consistently oriented surface). See polytope.hpp for the rules.
#include "uavinspect/geometry/polytope.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

namespace uavinspect {
namespace {

// Per-thread working storage of clip_into(), kept between calls so that the control loop's many
// cuts do not allocate once the buffers have grown.
struct ClipScratch {
  std::vector<double> dist;                                // signed distance per old vertex
  std::vector<signed char> cls;                            // +1 outside, 0 on, -1 inside
  std::vector<int> remap;                                  // old vertex -> new vertex or -1
  std::vector<std::pair<std::uint64_t, int>> edge_vertex;  // crossing edge -> new vertex
  std::vector<char> on_plane;                              // per new vertex
  std::vector<std::pair<int, int>> cap_edges;              // (from, to) of the cap boundary
  std::vector<int> cap_next;                               // per new vertex, -1 if none
  std::vector<int> poly;                                   // clipped face being built
  std::vector<int> cap;                                    // cap face being built
  std::vector<int> used;                                   // compaction map
  std::vector<std::pair<double, int>> angle;               // fallback cap ordering
};

ClipScratch& scratch() {
  thread_local ClipScratch s;
  return s;
}

// Twice the area and the perimeter of polygon idx over verts.
void polygon_measures(const std::vector<Vec3>& verts, const std::vector<int>& idx,
                      double* twice_area, double* perimeter) {
  const std::size_t n = idx.size();
  Vec3 cross_sum = Vec3::Zero();
  double per = 0.0;
  const Vec3& o = verts[static_cast<std::size_t>(idx[0])];
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = verts[static_cast<std::size_t>(idx[k])];
    const Vec3& b = verts[static_cast<std::size_t>(idx[(k + 1) % n])];
    per += (b - a).norm();
    if (k >= 1 && k + 1 < n) cross_sum += (a - o).cross(b - o);
  }
  *twice_area = cross_sum.norm();
  *perimeter = per;
}

// A face is a sliver when it is thinner than tol: 2 * area / perimeter < tol (for a sliver of
// width w this ratio is about w).
bool is_sliver(const std::vector<Vec3>& verts, const std::vector<int>& idx, double tol) {
  if (idx.size() < 3) return true;
  double twice_area = 0.0;
  double perimeter = 0.0;
  polygon_measures(verts, idx, &twice_area, &perimeter);
  return twice_area <= 0.0 || twice_area < tol * perimeter;
}

Vec3 vertex_mean(const std::vector<Vec3>& v) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : v) c += x;
  return v.empty() ? c : Vec3(c / static_cast<double>(v.size()));
}

void clear(ConvexPolytope& p) {
  p.vertices.clear();
  p.faces.clear();
}

}  // namespace

double ConvexPolytope::volume() const {
  if (empty()) return 0.0;
  // Divergence theorem with the vertex mean as apex (small lever arms, little rounding).
  const Vec3 c = vertex_mean(vertices);
  double six_v = 0.0;
  for (const PolytopeFace& f : faces) {
    const Vec3 a = vertices[static_cast<std::size_t>(f.vertices[0])] - c;
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const Vec3 b = vertices[static_cast<std::size_t>(f.vertices[k])] - c;
      const Vec3 d = vertices[static_cast<std::size_t>(f.vertices[k + 1])] - c;
      six_v += a.dot(b.cross(d));
    }
  }
  return six_v / 6.0;
}

Vec3 ConvexPolytope::centroid() const {
  Vec3 c = vertex_mean(vertices);
  if (empty()) return c;
  double six_v = 0.0;
  Vec3 moment = Vec3::Zero();  // sum of 6 vol_t * (a + b + d), apex c at the origin
  for (const PolytopeFace& f : faces) {
    const Vec3 a = vertices[static_cast<std::size_t>(f.vertices[0])] - c;
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const Vec3 b = vertices[static_cast<std::size_t>(f.vertices[k])] - c;
      const Vec3 d = vertices[static_cast<std::size_t>(f.vertices[k + 1])] - c;
      const double w = a.dot(b.cross(d));
      six_v += w;
      moment += w * (a + b + d);
    }
  }
  if (!(six_v > 0.0)) return c;  // degenerate: the vertex mean (documented)
  return c + moment / (4.0 * six_v);
}

double ConvexPolytope::diameter() const {
  double d2 = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (std::size_t j = i + 1; j < vertices.size(); ++j) {
      d2 = std::max(d2, (vertices[i] - vertices[j]).squaredNorm());
    }
  }
  return std::sqrt(d2);
}

double ConvexPolytope::max_distance_from(const Vec3& x) const {
  double d2 = 0.0;
  for (const Vec3& v : vertices) d2 = std::max(d2, (v - x).squaredNorm());
  return std::sqrt(d2);
}

bool ConvexPolytope::contains(const Vec3& x, double tol) const {
  if (empty()) return false;
  for (const PolytopeFace& f : faces) {
    if (f.plane.signed_distance(x) > tol) return false;
  }
  return true;
}

std::vector<int> ConvexPolytope::neighbour_ids() const {
  std::vector<int> ids;
  for (const PolytopeFace& f : faces) {
    if (f.source >= 0) ids.push_back(f.source);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<std::array<Vec3, 4>> ConvexPolytope::tetrahedra() const {
  std::vector<std::array<Vec3, 4>> tets;
  if (empty()) return tets;
  const Vec3& apex = vertices[0];
  for (const PolytopeFace& f : faces) {
    // Faces through the apex span zero volume with it.
    if (std::find(f.vertices.begin(), f.vertices.end(), 0) != f.vertices.end()) continue;
    const Vec3& a = vertices[static_cast<std::size_t>(f.vertices[0])];
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      tets.push_back({apex, a, vertices[static_cast<std::size_t>(f.vertices[k])],
                      vertices[static_cast<std::size_t>(f.vertices[k + 1])]});
    }
  }
  return tets;
}

double ConvexPolytope::face_area(std::size_t face) const {
  double twice_area = 0.0;
  double perimeter = 0.0;
  polygon_measures(vertices, faces.at(face).vertices, &twice_area, &perimeter);
  return 0.5 * twice_area;
}

ConvexPolytope make_box_polytope(const Box& box) {
  const bool finite = box.lo.allFinite() && box.hi.allFinite();
  if (!finite || !(box.lo.array() < box.hi.array()).all()) {
    std::ostringstream msg;
    msg << "make_box_polytope: region lo = [" << box.lo.transpose() << "], hi = ["
        << box.hi.transpose() << "]; expected finite lo < hi in every coordinate";
    throw InputError(msg.str());
  }
  ConvexPolytope p;
  p.vertices.reserve(8);
  // Vertex k has x = hi iff bit 0 of k, y = hi iff bit 1, z = hi iff bit 2.
  for (int k = 0; k < 8; ++k) {
    p.vertices.emplace_back((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                            (k & 4) ? box.hi.z() : box.lo.z());
  }
  struct Spec {
    std::array<int, 4> v;
    int axis;
    double sign;
  };
  // Counter-clockwise seen from outside; sources -1..-6 in the order of polytope.hpp.
  const std::array<Spec, 6> specs = {{{{0, 4, 6, 2}, 0, -1.0},
                                      {{1, 3, 7, 5}, 0, 1.0},
                                      {{0, 1, 5, 4}, 1, -1.0},
                                      {{2, 6, 7, 3}, 1, 1.0},
                                      {{0, 2, 3, 1}, 2, -1.0},
                                      {{4, 5, 7, 6}, 2, 1.0}}};
  p.faces.reserve(6);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const Spec& s = specs[k];
    PolytopeFace f;
    f.vertices.assign(s.v.begin(), s.v.end());
    f.plane.normal = Vec3::Zero();
    f.plane.normal[s.axis] = s.sign;
    f.plane.offset = s.sign > 0 ? box.hi[s.axis] : -box.lo[s.axis];
    f.source = kBoxFaceXLo - static_cast<int>(k);
    p.faces.push_back(std::move(f));
  }
  return p;
}

namespace {

/// One call of clip_into(): its input, the plane, and the scratch buffers it works in. The steps
/// run in the order clip_into() calls them; each reads what the earlier ones left in `s`.
struct Clipper {
  const ConvexPolytope& p;
  const HalfSpace& h;
  double tol;
  ClipScratch& s;
  ConvexPolytope& out;

  /// Signed distance and class (outside / on / inside) of every vertex. kUnchanged when none is
  /// outside, kEmpty when none is inside, else kClipped (the cut goes on).
  ClipResult classify() {
    const std::size_t nv = p.vertices.size();
    s.dist.resize(nv);
    s.cls.resize(nv);
    bool any_out = false;
    bool any_in = false;
    for (std::size_t i = 0; i < nv; ++i) {
      const double d = h.signed_distance(p.vertices[i]);
      s.dist[i] = d;
      s.cls[i] = d > tol ? 1 : (d < -tol ? -1 : 0);
      any_out = any_out || s.cls[i] > 0;
      any_in = any_in || s.cls[i] < 0;
    }
    if (!any_out) return ClipResult::kUnchanged;
    if (!any_in) return ClipResult::kEmpty;
    return ClipResult::kClipped;
  }

  /// Kept vertices (inside or on), in their old order.
  void keep_vertices() {
    const std::size_t nv = p.vertices.size();
    out.vertices.clear();
    s.on_plane.clear();
    s.remap.assign(nv, -1);
    for (std::size_t i = 0; i < nv; ++i) {
      if (s.cls[i] <= 0) {
        s.remap[i] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(p.vertices[i]);
        s.on_plane.push_back(s.cls[i] == 0 ? 1 : 0);
      }
    }
    s.edge_vertex.clear();
  }

  /// The new vertex where edge a-b crosses the plane, made once and shared by the edge's faces.
  int crossing_vertex(int a, int b) {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
                              static_cast<std::uint32_t>(b);
    for (const auto& e : s.edge_vertex) {
      if (e.first == key) return e.second;
    }
    const std::size_t ia = static_cast<std::size_t>(a);
    const std::size_t ib = static_cast<std::size_t>(b);
    const double t = s.dist[ia] / (s.dist[ia] - s.dist[ib]);
    Vec3 x = p.vertices[ia] + t * (p.vertices[ib] - p.vertices[ia]);
    x -= h.signed_distance(x) * h.normal;  // onto the plane (exact for axis-aligned planes)
    const int id = static_cast<int>(out.vertices.size());
    out.vertices.push_back(x);
    s.on_plane.push_back(1);
    s.edge_vertex.emplace_back(key, id);
    return id;
  }

  /// Clips every face into out.faces; collects the cap boundary from the on-plane edges of the
  /// kept faces. Returns the number of faces kept.
  std::size_t clip_faces() {
    s.cap_edges.clear();
    std::size_t nf = 0;
    for (const PolytopeFace& f : p.faces) {
      const std::size_t m = f.vertices.size();
      bool has_in = false;
      for (int a : f.vertices) has_in = has_in || s.cls[static_cast<std::size_t>(a)] < 0;
      if (!has_in) continue;  // entirely outside, or outside and touching the plane
      s.poly.clear();
      for (std::size_t k = 0; k < m; ++k) {
        const int a = f.vertices[k];
        const int b = f.vertices[(k + 1) % m];
        const int ca = s.cls[static_cast<std::size_t>(a)];
        const int cb = s.cls[static_cast<std::size_t>(b)];
        if (ca <= 0) s.poly.push_back(s.remap[static_cast<std::size_t>(a)]);
        if (ca * cb < 0) s.poly.push_back(crossing_vertex(a, b));
      }
      const std::size_t n = s.poly.size();
      for (std::size_t k = 0; k < n; ++k) {
        const int u = s.poly[k];
        const int w = s.poly[(k + 1) % n];
        // The face runs u -> w along the plane, so the cap (its neighbour there) runs w -> u.
        if (s.on_plane[static_cast<std::size_t>(u)] && s.on_plane[static_cast<std::size_t>(w)]) {
          s.cap_edges.emplace_back(w, u);
        }
      }
      add_face(nf, s.poly, f.plane, f.source);
    }
    return nf;
  }

  /// Sets face nf (reusing out's storage) to `vertices` on `plane`, from `source` (kSliverFace
  /// for a sliver of a generator's face), and counts it.
  void add_face(std::size_t& nf, const std::vector<int>& vertices, const HalfSpace& plane,
                int source) {
    if (nf == out.faces.size()) out.faces.emplace_back();
    PolytopeFace& g = out.faces[nf++];
    g.vertices.assign(vertices.begin(), vertices.end());
    g.plane = plane;
    g.source = source >= 0 && is_sliver(out.vertices, vertices, tol) ? kSliverFace : source;
  }

  /// An on-plane edge shared by two kept faces (seen in both directions) lies between them, not
  /// on the cap: possible when an edge shorter than tol has both ends within tol of the plane.
  void drop_shared_cap_edges() {
    std::size_t a = 0;
    while (a < s.cap_edges.size()) {
      const auto twin =
          std::find(s.cap_edges.begin() + static_cast<std::ptrdiff_t>(a) + 1, s.cap_edges.end(),
                    std::make_pair(s.cap_edges[a].second, s.cap_edges[a].first));
      if (twin == s.cap_edges.end()) {
        ++a;
        continue;
      }
      *twin = s.cap_edges.back();  // remove both, then look at what moved into slot a
      s.cap_edges.pop_back();
      s.cap_edges[a] = s.cap_edges.back();
      s.cap_edges.pop_back();
    }
  }

  /// Chains the cap boundary into s.cap. False unless each cap vertex has exactly one successor
  /// and they form one cycle.
  bool chain_cap() {
    s.cap.clear();
    s.cap_next.assign(out.vertices.size(), -1);
    bool chained = !s.cap_edges.empty();
    std::size_t distinct = 0;
    for (const auto& [from, to] : s.cap_edges) {
      int& nx = s.cap_next[static_cast<std::size_t>(from)];
      if (nx == -1) {
        nx = to;
        ++distinct;
      } else if (nx != to) {
        chained = false;
      }
    }
    if (chained) {
      const int start = s.cap_edges.front().first;
      int cur = start;
      do {
        s.cap.push_back(cur);
        cur = s.cap_next[static_cast<std::size_t>(cur)];
      } while (cur != -1 && cur != start && s.cap.size() <= distinct);
      chained = cur == start && s.cap.size() == distinct;
    }
    return chained;
  }

  /// Inconsistent topology from near-degenerate input: the cap as the on-plane vertices of the
  /// first nf faces ordered by angle around the plane normal (counter-clockwise seen from outside).
  void cap_by_angle(std::size_t nf) {
    s.cap.clear();
    s.used.assign(out.vertices.size(), 0);
    for (std::size_t k = 0; k < nf; ++k) {
      for (int v : out.faces[k].vertices) {
        if (s.on_plane[static_cast<std::size_t>(v)] && !s.used[static_cast<std::size_t>(v)]) {
          s.used[static_cast<std::size_t>(v)] = 1;
          s.cap.push_back(v);
        }
      }
    }
    if (s.cap.size() < 3) return;
    Vec3 c = Vec3::Zero();
    for (int v : s.cap) c += out.vertices[static_cast<std::size_t>(v)];
    c /= static_cast<double>(s.cap.size());
    const Vec3 u = h.normal.unitOrthogonal();
    const Vec3 w = h.normal.cross(u);
    s.angle.clear();
    for (int v : s.cap) {
      const Vec3 r = out.vertices[static_cast<std::size_t>(v)] - c;
      s.angle.emplace_back(std::atan2(r.dot(w), r.dot(u)), v);
    }
    std::sort(s.angle.begin(), s.angle.end());
    for (std::size_t k = 0; k < s.cap.size(); ++k) s.cap[k] = s.angle[k].second;
  }

  /// Drops vertices no face uses any more (e.g. on-plane vertices of removed parts).
  void drop_unused_vertices() {
    s.used.assign(out.vertices.size(), -1);
    for (const PolytopeFace& g : out.faces) {
      for (int v : g.vertices) s.used[static_cast<std::size_t>(v)] = 0;
    }
    int next = 0;
    for (std::size_t i = 0; i < out.vertices.size(); ++i) {
      if (s.used[i] == 0) {
        s.used[i] = next;
        out.vertices[static_cast<std::size_t>(next)] = out.vertices[i];
        ++next;
      }
    }
    out.vertices.resize(static_cast<std::size_t>(next));
    for (PolytopeFace& g : out.faces) {
      for (int& v : g.vertices) v = s.used[static_cast<std::size_t>(v)];
    }
  }
};

void check_clip_input(const HalfSpace& h, double tol) {
  const double nn = h.normal.norm();
  if (!(std::abs(nn - 1.0) <= 1e-6) || !std::isfinite(h.offset) || !(tol >= 0.0)) {
    std::ostringstream msg;
    msg << "clip: half-space normal [" << h.normal.transpose() << "] (length " << nn << "), offset "
        << h.offset << ", tol " << tol << "; expected a unit normal, a finite offset and tol >= 0";
    throw InputError(msg.str());
  }
}

}  // namespace

ClipResult clip_into(const ConvexPolytope& p, const HalfSpace& h, int source, ConvexPolytope& out,
                     double tol) {
  assert(&out != &p);
  check_clip_input(h, tol);
  if (p.empty()) {
    clear(out);
    return ClipResult::kEmpty;
  }
  Clipper c{p, h, tol, scratch(), out};
  const ClipResult cut = c.classify();
  if (cut == ClipResult::kUnchanged) return cut;
  if (cut == ClipResult::kEmpty) {
    clear(out);
    return cut;
  }
  c.keep_vertices();
  std::size_t nf = c.clip_faces();
  c.drop_shared_cap_edges();
  if (!c.chain_cap()) c.cap_by_angle(nf);
  if (c.s.cap.size() >= 3) c.add_face(nf, c.s.cap, h, source);
  out.faces.resize(nf);
  if (nf < 4) {  // a closed polytope has at least four faces
    clear(out);
    return ClipResult::kEmpty;
  }
  c.drop_unused_vertices();
  return ClipResult::kClipped;
}

ConvexPolytope clip(const ConvexPolytope& p, const HalfSpace& h, int source, double tol) {
  ConvexPolytope out;
  switch (clip_into(p, h, source, out, tol)) {
    case ClipResult::kUnchanged:
      return p;
    case ClipResult::kClipped:
      return out;
    case ClipResult::kEmpty:
      break;
  }
  return {};
}

}  // namespace uavinspect
