// Tests of the convex-polytope clipper and the Voronoi cell of eq. (8) against analytic answers
// and independent brute-force references: nearest-generator labelling of sample points, and the
// bisector face of each pair built as a polygon on the bisector plane and clipped (in this file,
// by a separate Sutherland-Hodgman routine) by Q and every other bisector.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "uavinspect/geometry/voronoi.hpp"

namespace uavinspect {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers and independent references.

HalfSpace plane(const Vec3& n, double offset) {
  const double len = n.norm();
  return HalfSpace{n / len, offset / len};
}

HalfSpace bisector(const Vec3& pi, const Vec3& pj) {  // {q : |q - pi| <= |q - pj|}
  return plane(pj - pi, 0.5 * (pj.squaredNorm() - pi.squaredNorm()));
}

std::vector<Generator> random_generators(const Box& q, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Generator> g;
  for (int i = 0; i < n; ++i) {
    const Vec3 r(u(rng), u(rng), u(rng));
    g.push_back({i, q.lo + r.cwiseProduct(q.size())});
  }
  return g;
}

std::vector<Generator> all_but(const std::vector<Generator>& g, std::size_t i) {
  std::vector<Generator> o;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (k != i) o.push_back(g[k]);
  }
  return o;
}

std::vector<VoronoiCell> all_cells(const Box& q, const std::vector<Generator>& g) {
  std::vector<VoronoiCell> cells;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto others = all_but(g, i);
    cells.push_back(voronoi_cell(q, g[i].position, g[i].id, others));
  }
  return cells;
}

// Sutherland-Hodgman on a planar 3-D polygon (independent of the library's clipper).
std::vector<Vec3> clip_poly(const std::vector<Vec3>& poly, const HalfSpace& h) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec3& a = poly[k];
    const Vec3& b = poly[(k + 1) % poly.size()];
    const double da = h.signed_distance(a), db = h.signed_distance(b);
    if (da <= 0) out.push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + da / (da - db) * (b - a));
  }
  return out;
}

double poly_area(const std::vector<Vec3>& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t k = 1; k + 1 < p.size(); ++k) s += (p[k] - p[0]).cross(p[k + 1] - p[0]);
  return 0.5 * s.norm();
}

double poly_perimeter(const std::vector<Vec3>& p) {
  double s = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) s += (p[(k + 1) % p.size()] - p[k]).norm();
  return s;
}

std::array<HalfSpace, 6> box_halfspaces(const Box& q) {
  return {plane({-1, 0, 0}, -q.lo.x()), plane({1, 0, 0}, q.hi.x()),   plane({0, -1, 0}, -q.lo.y()),
          plane({0, 1, 0}, q.hi.y()),   plane({0, 0, -1}, -q.lo.z()), plane({0, 0, 1}, q.hi.z())};
}

// Area of the face V_i shares with V_j: a large square on the bisector plane clipped by Q and by
// every other bisector of i.
double brute_force_face_area(const Box& q, const std::vector<Generator>& g, std::size_t i,
                             std::size_t j) {
  const HalfSpace b = bisector(g[i].position, g[j].position);
  const Vec3 origin = b.offset * b.normal;
  const Vec3 u = b.normal.unitOrthogonal(), v = b.normal.cross(u);
  const double r = 10.0 * (q.diameter() + origin.norm() + q.hi.norm());
  std::vector<Vec3> poly = {origin - r * u - r * v, origin + r * u - r * v, origin + r * u + r * v,
                            origin - r * u + r * v};
  for (const HalfSpace& h : box_halfspaces(q)) poly = clip_poly(poly, h);
  for (std::size_t k = 0; k < g.size() && poly.size() >= 3; ++k) {
    if (k != i && k != j) poly = clip_poly(poly, bisector(g[i].position, g[k].position));
  }
  return poly.size() >= 3 ? poly_area(poly) : 0.0;
}

// Width 2 * area / perimeter of that face (0 when there is none).
double brute_force_face_width(const Box& q, const std::vector<Generator>& g, std::size_t i,
                              std::size_t j) {
  const HalfSpace b = bisector(g[i].position, g[j].position);
  const Vec3 origin = b.offset * b.normal;
  const Vec3 u = b.normal.unitOrthogonal(), v = b.normal.cross(u);
  const double r = 10.0 * (q.diameter() + origin.norm() + q.hi.norm());
  std::vector<Vec3> poly = {origin - r * u - r * v, origin + r * u - r * v, origin + r * u + r * v,
                            origin - r * u + r * v};
  for (const HalfSpace& h : box_halfspaces(q)) poly = clip_poly(poly, h);
  for (std::size_t k = 0; k < g.size() && poly.size() >= 3; ++k) {
    if (k != i && k != j) poly = clip_poly(poly, bisector(g[i].position, g[k].position));
  }
  return poly.size() >= 3 ? 2.0 * poly_area(poly) / poly_perimeter(poly) : 0.0;
}

std::vector<int> brute_force_neighbours(const Box& q, const std::vector<Generator>& g,
                                        std::size_t i) {
  std::vector<int> ids;
  for (std::size_t j = 0; j < g.size(); ++j) {
    if (j != i && brute_force_face_area(q, g, i, j) > 1e-9) ids.push_back(g[j].id);
  }
  return ids;
}

// Structural check: faces are planar polygons on their planes, counter-clockwise seen from
// outside, and every directed edge has exactly one reverse twin (closed, oriented surface).
void expect_well_formed(const ConvexPolytope& p, const std::string& what) {
  std::map<std::pair<int, int>, int> edges;
  for (const PolytopeFace& f : p.faces) {
    ASSERT_GE(f.vertices.size(), 3u) << what;
    Vec3 newell = Vec3::Zero();
    for (std::size_t k = 0; k < f.vertices.size(); ++k) {
      const int a = f.vertices[k], b = f.vertices[(k + 1) % f.vertices.size()];
      ++edges[{a, b}];
      EXPECT_NEAR(f.plane.signed_distance(p.vertices[static_cast<std::size_t>(a)]), 0.0, 1e-9)
          << what;
      const Vec3& o = p.vertices[static_cast<std::size_t>(f.vertices[0])];
      newell += (p.vertices[static_cast<std::size_t>(a)] - o)
                    .cross(p.vertices[static_cast<std::size_t>(b)] - o);
    }
    // Orientation: the vector area points along the outward normal. Vertices may be off the
    // plane by the clip tolerance (1e-9 m), which tilts faces of width w by about 1e-9 / w.
    double perimeter = 0.0;
    for (std::size_t k = 0; k < f.vertices.size(); ++k) {
      perimeter += (p.vertices[static_cast<std::size_t>(f.vertices[(k + 1) % f.vertices.size()])] -
                    p.vertices[static_cast<std::size_t>(f.vertices[k])])
                       .norm();
    }
    const double width = newell.norm() / perimeter;
    if (width > 1e-6) {
      EXPECT_GT(newell.normalized().dot(f.plane.normal), 1.0 - 1e-6)
          << what << ", face area " << 0.5 * newell.norm();
    }
    if (f.source >= 0) {
      EXPECT_GE(width, 1e-9) << what;
    }
    EXPECT_NEAR(f.plane.normal.norm(), 1.0, 1e-12) << what;
  }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1) << what;
    const auto twin = edges.find({e.second, e.first});
    EXPECT_TRUE(twin != edges.end() && twin->second == 1)
        << what << " edge " << e.first << "-" << e.second;
  }
}

double tetra_volume(const std::array<Vec3, 4>& t) {
  return (t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0])) / 6.0;
}

// ---------------------------------------------------------------------------------------------
// Polytope.

TEST(Polytope, BoxHasSixConsistentFaces) {
  const Box q{{1, 2, 3}, {4, 7, 11}};
  const ConvexPolytope p = make_box_polytope(q);
  ASSERT_EQ(p.vertices.size(), 8u);
  ASSERT_EQ(p.faces.size(), 6u);
  expect_well_formed(p, "box");
  for (int k = 0; k < 6; ++k) EXPECT_EQ(p.faces[static_cast<std::size_t>(k)].source, -1 - k);
  EXPECT_EQ(p.faces[0].plane.normal, Vec3(-1, 0, 0));
  EXPECT_EQ(p.faces[5].plane.normal, Vec3(0, 0, 1));
  EXPECT_NEAR(p.volume(), 3.0 * 5.0 * 8.0, 1e-12);
  EXPECT_LT((p.centroid() - Vec3(2.5, 4.5, 7.0)).norm(), 1e-12);
  EXPECT_NEAR(p.diameter(), std::sqrt(9.0 + 25.0 + 64.0), 1e-12);
  EXPECT_NEAR(p.max_distance_from(Vec3(1, 2, 3)), std::sqrt(9.0 + 25.0 + 64.0), 1e-12);
  EXPECT_NEAR(p.face_area(0), 5.0 * 8.0, 1e-12);
  EXPECT_TRUE(p.contains(Vec3(1, 2, 3)));
  EXPECT_TRUE(p.contains(Vec3(2, 3, 4)));
  EXPECT_FALSE(p.contains(Vec3(0.9, 3, 4)));
  EXPECT_TRUE(p.neighbour_ids().empty());
}

TEST(Polytope, BadBoxThrowsNamingTheValues) {
  try {
    (void)make_box_polytope(Box{{0, 0, 0}, {1, -1, 1}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lo < hi"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)clip(make_box_polytope(Box{}), HalfSpace{{2, 0, 0}, 1}, 0), InputError);
}

TEST(Polytope, HalfBoxCentroidAndVolumeAreAnalytic) {
  const Box q{{0, 0, 0}, {4, 2, 6}};
  const ConvexPolytope p = make_box_polytope(q);
  // Axis cut x <= 1: a 1 x 2 x 6 box.
  const ConvexPolytope a = clip(p, plane({1, 0, 0}, 1.0), 7);
  expect_well_formed(a, "axis cut");
  EXPECT_NEAR(a.volume(), 12.0, 1e-12);
  EXPECT_LT((a.centroid() - Vec3(0.5, 1, 3)).norm(), 1e-12);
  EXPECT_EQ(a.vertices.size(), 8u);
  EXPECT_EQ(a.neighbour_ids(), std::vector<int>{7});
  // Diagonal cut x/4 + y/2 <= 1 through two opposite vertical edges: a triangular prism whose
  // centroid is the triangle's, (4/3, 2/3), at mid-height.
  const ConvexPolytope d = clip(p, plane({0.5, 1, 0}, 2.0), 3);
  expect_well_formed(d, "diagonal cut");
  EXPECT_EQ(d.vertices.size(), 6u);  // the cut passes exactly through four box vertices
  EXPECT_EQ(d.faces.size(), 5u);
  EXPECT_NEAR(d.volume(), 24.0, 1e-12);
  EXPECT_LT((d.centroid() - Vec3(4.0 / 3.0, 2.0 / 3.0, 3.0)).norm(), 1e-12);
  // Corner cut x + y + z <= 1: the tetrahedron of volume 1/6 and centroid (1/4, 1/4, 1/4).
  const ConvexPolytope t = clip(p, plane({1, 1, 1}, 1.0), 0);
  expect_well_formed(t, "corner cut");
  EXPECT_EQ(t.vertices.size(), 4u);
  EXPECT_NEAR(t.volume(), 1.0 / 6.0, 1e-14);
  EXPECT_LT((t.centroid() - Vec3(0.25, 0.25, 0.25)).norm(), 1e-14);
}

TEST(Polytope, TouchingPlanesLeaveThePolytopeUnchanged) {
  const ConvexPolytope p = make_box_polytope(Box{{0, 0, 0}, {1, 1, 1}});
  const std::array<HalfSpace, 4> touching = {
      plane({1, 1, 1}, 3.0),           // at the vertex (1, 1, 1)
      plane({1, 1, 0}, 2.0),           // along the edge x = y = 1
      plane({1, 0, 0}, 1.0),           // over the face x = 1
      plane({1, 0, 0}, 1.0 + 5e-10)};  // within tolerance of that face
  for (const HalfSpace& h : touching) {
    ConvexPolytope out;
    EXPECT_EQ(clip_into(p, h, 42, out), ClipResult::kUnchanged);
    const ConvexPolytope c = clip(p, h, 42);
    EXPECT_EQ(c.faces.size(), 6u);
    EXPECT_TRUE(c.neighbour_ids().empty());
  }
  // Only touching from the inside side: nothing remains.
  EXPECT_TRUE(clip(p, plane({-1, 0, 0}, -1.0), 1).empty());  // x >= 1
  EXPECT_TRUE(clip(p, plane({1, 1, 1}, 0.0), 1).empty());    // x + y + z <= 0
  EXPECT_TRUE(clip(ConvexPolytope{}, plane({1, 0, 0}, 0.5), 1).empty());
}

TEST(Polytope, RepeatedCutsThroughSharedVerticesStayExact) {
  // Cut the unit cube into its eighth [0, 0.5]^3 by six planes, three of them through the
  // vertices the others made; then add the redundant diagonal planes of a lattice.
  ConvexPolytope p = make_box_polytope(Box{{0, 0, 0}, {1, 1, 1}});
  p = clip(p, plane({1, 0, 0}, 0.5), 1);
  p = clip(p, plane({0, 1, 0}, 0.5), 2);
  p = clip(p, plane({1, 1, 0}, 1.0), 3);  // through the edge x = y = 0.5: no face
  p = clip(p, plane({0, 0, 1}, 0.5), 4);
  p = clip(p, plane({1, 1, 1}, 1.5), 5);  // through the vertex (0.5, 0.5, 0.5): no face
  p = clip(p, plane({1, 0, 0}, 0.5), 6);  // the same plane again: no second face
  expect_well_formed(p, "eighth");
  EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_EQ(p.faces.size(), 6u);
  EXPECT_EQ(p.neighbour_ids(), (std::vector<int>{1, 2, 4}));
  EXPECT_NEAR(p.volume(), 0.125, 1e-15);
  EXPECT_LT((p.centroid() - Vec3(0.25, 0.25, 0.25)).norm(), 1e-15);
}

TEST(Polytope, ClipOfAPolytopeWithTJunctionsStillGivesTheVolume) {
  // The unit cube with its face x = 1 split into two coplanar halves at y = 0.5, whose middle
  // vertices (1, 0.5, 0) and (1, 0.5, 1) the faces z = 0 and z = 1 do not list (T-junctions).
  // Cutting at y = 0.75 then crosses the edge (1,0,0)-(1,1,0) and the half edge (1,.5,0)-(1,1,0)
  // separately, so the cap boundary cannot be chained and the angular fallback orders it.
  ConvexPolytope p = make_box_polytope(Box{{0, 0, 0}, {1, 1, 1}});
  p.vertices.emplace_back(1, 0.5, 0);  // 8
  p.vertices.emplace_back(1, 0.5, 1);  // 9
  PolytopeFace upper = p.faces[1];
  p.faces[1].vertices = {1, 8, 9, 5};  // x = 1, y <= 0.5
  upper.vertices = {8, 3, 7, 9};       // x = 1, y >= 0.5
  p.faces.push_back(upper);
  ASSERT_NEAR(p.volume(), 1.0, 1e-15);
  const ConvexPolytope c = clip(p, plane({0, 1, 0}, 0.75), 9);
  EXPECT_NEAR(c.volume(), 0.75, 1e-12);
  EXPECT_LT((c.centroid() - Vec3(0.5, 0.375, 0.5)).norm(), 1e-12);
  EXPECT_EQ(c.neighbour_ids(), std::vector<int>{9});
  for (const Vec3& v : c.vertices) EXPECT_LE(v.y(), 0.75 + 1e-15);
}

TEST(Polytope, TetrahedraCoverTheVolumeExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Box q{{-1, -1, -1}, {1, 1, 1}};
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    ConvexPolytope p = make_box_polytope(q);
    const int cuts = 1 + trial % 12;
    for (int c = 0; c < cuts && !p.empty(); ++c) {
      const Vec3 n(u(rng), u(rng), u(rng));
      p = clip(p, plane(n, 0.3 * n.norm() * (u(rng) + 1.0)), c);
    }
    if (p.empty()) continue;
    expect_well_formed(p, "random cuts");
    double sum = 0.0;
    Vec3 moment = Vec3::Zero();
    for (const auto& t : p.tetrahedra()) {
      const double v = tetra_volume(t);
      EXPECT_GE(v, -1e-15);
      sum += v;
      moment += v * (t[0] + t[1] + t[2] + t[3]) / 4.0;
    }
    worst = std::max(worst, std::abs(sum - p.volume()) / p.volume());
    EXPECT_NEAR(sum, p.volume(), 1e-12 * p.volume());
    EXPECT_LT((moment / sum - p.centroid()).norm(), 1e-12);
    EXPECT_TRUE(p.contains(p.centroid()));
  }
  std::cout << "[tetrahedra] worst relative volume mismatch " << worst << "\n";
}

// ---------------------------------------------------------------------------------------------
// Voronoi cell.

TEST(Voronoi, TwoGeneratorsSplitTheBoxAtTheBisector) {
  const Box q{{0, 0, 0}, {4, 2, 1}};
  const std::vector<Generator> g = {{0, {1, 1, 0.5}}, {1, {2, 1, 0.5}}};
  const auto cells = all_cells(q, g);
  EXPECT_NEAR(cells[0].polytope.volume(), 1.5 * 2.0, 1e-12);  // x <= 1.5
  EXPECT_NEAR(cells[1].polytope.volume(), 2.5 * 2.0, 1e-12);
  EXPECT_LT((cells[0].polytope.centroid() - Vec3(0.75, 1, 0.5)).norm(), 1e-12);
  EXPECT_LT((cells[1].polytope.centroid() - Vec3(2.75, 1, 0.5)).norm(), 1e-12);
  EXPECT_EQ(cells[0].neighbours, std::vector<int>{1});
  EXPECT_EQ(cells[1].neighbours, std::vector<int>{0});
  EXPECT_EQ(cells[0].status, CellStatus::kOk);

  // Oblique: generators symmetric about the centre of the box split it into equal halves.
  const Box c{{0, 0, 0}, {2, 2, 2}};
  const Vec3 d(0.3, -0.2, 0.45);
  const std::vector<Generator> s = {{0, Vec3(1, 1, 1) - d}, {1, Vec3(1, 1, 1) + d}};
  const auto halves = all_cells(c, s);
  EXPECT_NEAR(halves[0].polytope.volume(), 4.0, 1e-12);
  EXPECT_NEAR(halves[1].polytope.volume(), 4.0, 1e-12);
  // Central symmetry maps one centroid onto the other.
  EXPECT_LT((halves[0].polytope.centroid() + halves[1].polytope.centroid() - Vec3(2, 2, 2)).norm(),
            1e-12);
}

class VoronoiRandom : public ::testing::TestWithParam<int> {};

TEST_P(VoronoiRandom, CellsPartitionTheRegion) {
  const int n = GetParam();
  const Box q;  // the paper's 180 x 180 x 40 m region
  const auto g = random_generators(q, n, 1000 + static_cast<std::uint64_t>(n));
  const auto cells = all_cells(q, g);

  // Volumes sum to |Q|.
  double sum = 0.0;
  for (const auto& c : cells) {
    EXPECT_EQ(c.status, CellStatus::kOk);
    sum += c.polytope.volume();
  }
  const double rel = std::abs(sum - q.volume()) / q.volume();
  EXPECT_LT(rel, 1e-9);

  std::size_t faces = 0, vertices = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const ConvexPolytope& p = cells[i].polytope;
    expect_well_formed(p, "cell " + std::to_string(i));
    faces += p.faces.size();
    vertices += p.vertices.size();
    EXPECT_TRUE(p.contains(g[i].position));
    // Every vertex satisfies every half-space of eq. (8) and of Q.
    for (const Vec3& v : p.vertices) {
      EXPECT_TRUE(q.contains(v, 1e-9));
      for (std::size_t j = 0; j < g.size(); ++j) {
        if (j == i) continue;
        EXPECT_LE(bisector(g[i].position, g[j].position).signed_distance(v), 1e-9);
      }
    }
    // Neighbours: symmetric and equal to the brute-force reference.
    EXPECT_EQ(cells[i].neighbours, brute_force_neighbours(q, g, i)) << "cell " << i;
    EXPECT_EQ(cells[i].neighbours, p.neighbour_ids());
    for (int j : cells[i].neighbours) {
      const auto& nj = cells[static_cast<std::size_t>(j)].neighbours;
      EXPECT_TRUE(std::binary_search(nj.begin(), nj.end(), g[i].id));
    }
  }

  // No overlap, no gap: every sample point lies in the cell of its nearest generator, and in
  // another cell only when it is within boundary tolerance of being equidistant.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int samples = 4000;
  int multiple = 0;
  for (int s = 0; s < samples; ++s) {
    const Vec3 x = q.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(q.size());
    std::size_t best = 0;
    for (std::size_t k = 1; k < g.size(); ++k) {
      if ((x - g[k].position).norm() < (x - g[best].position).norm()) best = k;
    }
    int in = 0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!cells[k].polytope.contains(x, 1e-9)) continue;
      ++in;
      if (k != best) {
        EXPECT_LT((x - g[k].position).norm() - (x - g[best].position).norm(), 1e-6);
      }
    }
    EXPECT_TRUE(cells[best].polytope.contains(x, 1e-9));
    EXPECT_GE(in, 1);
    if (in > 1) ++multiple;
  }
  EXPECT_EQ(multiple, 0);
  std::cout << "[random N=" << n << "] volume sum rel error " << rel << ", mean faces "
            << static_cast<double>(faces) / n << ", mean vertices "
            << static_cast<double>(vertices) / n << "\n";
}

INSTANTIATE_TEST_SUITE_P(N, VoronoiRandom, ::testing::Values(2, 5, 20, 100));

TEST(Voronoi, EarlyStopMatchesClippingByEveryBisector) {
  const Box q;
  const auto g = random_generators(q, 60, 4242);
  double worst = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto others = all_but(g, i);
    const VoronoiCell c = voronoi_cell(q, g[i].position, g[i].id, others);
    ConvexPolytope ref = make_box_polytope(q);
    for (const Generator& o : others) ref = clip(ref, bisector(g[i].position, o.position), o.id);
    worst = std::max(worst, std::abs(c.polytope.volume() - ref.volume()) / ref.volume());
    EXPECT_NEAR(c.polytope.volume(), ref.volume(), 1e-9 * ref.volume());
    EXPECT_EQ(c.neighbours, ref.neighbour_ids());
    EXPECT_EQ(c.polytope.vertices.size(), ref.vertices.size());
  }
  std::cout << "[early stop] worst relative volume difference " << worst << "\n";
}

struct LatticeCase {
  Box region;
  int nx, ny, nz;
};

class VoronoiLattice : public ::testing::TestWithParam<LatticeCase> {};

TEST_P(VoronoiLattice, GivesExactBoxesAndFaceNeighbours) {
  const LatticeCase lc = GetParam();
  const Vec3 h = lc.region.size().cwiseQuotient(Vec3(lc.nx, lc.ny, lc.nz));
  std::vector<Generator> g;
  std::vector<std::array<int, 3>> index;
  for (int i = 0; i < lc.nx; ++i) {
    for (int j = 0; j < lc.ny; ++j) {
      for (int k = 0; k < lc.nz; ++k) {
        g.push_back({static_cast<int>(g.size()),
                     lc.region.lo + Vec3(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(h)});
        index.push_back({i, j, k});
      }
    }
  }
  const auto cells = all_cells(lc.region, g);
  const double volume = h.prod();
  for (std::size_t a = 0; a < g.size(); ++a) {
    const ConvexPolytope& p = cells[a].polytope;
    expect_well_formed(p, "lattice cell");
    EXPECT_EQ(p.vertices.size(), 8u);
    EXPECT_EQ(p.faces.size(), 6u);
    EXPECT_NEAR(p.volume(), volume, 1e-12 * volume);
    EXPECT_LT((p.centroid() - g[a].position).norm(), 1e-12);
    for (std::size_t f = 0; f < p.faces.size(); ++f)
      EXPECT_GT(p.face_area(f), 0.1 * h.minCoeff() * h.minCoeff());
    std::vector<int> expected;
    for (std::size_t b = 0; b < g.size(); ++b) {
      const int manhattan = std::abs(index[a][0] - index[b][0]) +
                            std::abs(index[a][1] - index[b][1]) +
                            std::abs(index[a][2] - index[b][2]);
      if (manhattan == 1) expected.push_back(g[b].id);
    }
    EXPECT_EQ(cells[a].neighbours, expected) << "cell " << a;
  }
  if (lc.nx == 3 && lc.ny == 3 && lc.nz == 3) {
    EXPECT_EQ(cells[13].neighbours.size(), 6u);  // the centre
    EXPECT_EQ(cells[0].neighbours.size(), 3u);   // a corner
  }
}

INSTANTIATE_TEST_SUITE_P(
    Grids, VoronoiLattice,
    ::testing::Values(LatticeCase{Box{{0, 0, 0}, {3, 3, 3}}, 3, 3, 3},  // exact in binary
                      LatticeCase{Box{{0, 0, 0}, {1, 1, 1}}, 3, 3, 3},  // thirds: inexact
                      LatticeCase{Box{{-0.7, 0.1, 2.3}, {0.9, 1.3, 3.1}}, 3, 3, 3},
                      LatticeCase{Box{}, 4, 4, 2},  // the paper's region
                      LatticeCase{Box{{0, 0, 0}, {1, 1, 1}}, 5, 5, 5}));

class VoronoiPerturbedLattice : public ::testing::TestWithParam<double> {};

TEST_P(VoronoiPerturbedLattice, StaysConsistentNearDegeneracy) {
  // A 4x4x4 unit lattice with every generator moved by up to `noise` [m]: below the tolerance
  // (1e-9 m) it must still give the face neighbours only; above it the tiny true contacts appear
  // and must agree with the brute-force faces (width 2 * area / perimeter > 1e-9 m).
  const double noise = GetParam();
  const Box q{{0, 0, 0}, {4, 4, 4}};
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Generator> g;
  std::vector<std::array<int, 3>> index;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) {
        const Vec3 jitter(u(rng), u(rng), u(rng));
        g.push_back({static_cast<int>(g.size()), Vec3(i + 0.5, j + 0.5, k + 0.5) + noise * jitter});
        index.push_back({i, j, k});
      }
    }
  }
  const auto cells = all_cells(q, g);
  double sum = 0.0;
  std::size_t contacts = 0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const ConvexPolytope& p = cells[a].polytope;
    expect_well_formed(p, "perturbed lattice cell");
    sum += p.volume();
    EXPECT_NEAR(p.volume(), 1.0, 100.0 * noise + 1e-12);
    std::vector<int> reference;
    for (std::size_t b = 0; b < g.size(); ++b) {
      if (b != a && brute_force_face_width(q, g, a, b) > 1e-9) reference.push_back(g[b].id);
    }
    if (noise < 1e-9) {
      std::vector<int> face_neighbours;
      for (std::size_t b = 0; b < g.size(); ++b) {
        const int manhattan = std::abs(index[a][0] - index[b][0]) +
                              std::abs(index[a][1] - index[b][1]) +
                              std::abs(index[a][2] - index[b][2]);
        if (manhattan == 1) face_neighbours.push_back(g[b].id);
      }
      EXPECT_EQ(cells[a].neighbours, face_neighbours) << "cell " << a;
      EXPECT_EQ(p.faces.size(), 6u);
    } else if (noise > 1e-8) {
      EXPECT_EQ(cells[a].neighbours, reference) << "cell " << a;
    } else {
      // Contacts about as thin as the tolerance: which side of 1e-9 m a width lands on depends
      // on rounding, so only widths clear of it by a factor 3 are asserted.
      for (std::size_t b = 0; b < g.size(); ++b) {
        if (b == a) continue;
        const double w = brute_force_face_width(q, g, a, b);
        const bool listed =
            std::binary_search(cells[a].neighbours.begin(), cells[a].neighbours.end(), g[b].id);
        if (listed != (w > 1e-9)) {
          std::cout << "[perturbed lattice noise " << noise << "] cell " << a << " / " << b
                    << ": listed " << listed << ", brute-force width " << w << "\n";
        }
        if (w > 3e-9) {
          EXPECT_TRUE(listed) << "cell " << a << " / " << b << " width " << w;
        }
        if (w < 0.3e-9) {
          EXPECT_FALSE(listed) << "cell " << a << " / " << b << " width " << w;
        }
      }
    }
    contacts += cells[a].neighbours.size();
  }
  EXPECT_NEAR(sum, q.volume(), 1e-9 * q.volume());
  std::cout << "[perturbed lattice noise " << noise << "] mean neighbours "
            << static_cast<double>(contacts) / static_cast<double>(g.size())
            << ", volume sum rel error " << std::abs(sum - q.volume()) / q.volume() << "\n";
}

INSTANTIATE_TEST_SUITE_P(Noise, VoronoiPerturbedLattice,
                         ::testing::Values(1e-11, 3e-9, 1e-6, 1e-3));

TEST(Voronoi, RandomLatticeSubsetsWithManyDegenerateVertices) {
  // Generators at random distinct integer points of a 7x7x7 grid: many co-spherical groups, so
  // many vertices where four or more cells meet and many zero-area contacts. The partition must
  // stay exact and the neighbours must be the positive-area faces only.
  const Box q{{0, 0, 0}, {7, 7, 7}};
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> c(0, 6);
  std::size_t zero_area_contacts = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::set<std::array<int, 3>> points;
    while (points.size() < 12u + 8u * static_cast<std::size_t>(trial)) {
      points.insert({c(rng), c(rng), c(rng)});
    }
    std::vector<Generator> g;
    for (const auto& pt : points) {
      g.push_back({static_cast<int>(g.size()), Vec3(pt[0] + 0.5, pt[1] + 0.5, pt[2] + 0.5)});
    }
    const auto cells = all_cells(q, g);
    double sum = 0.0;
    for (std::size_t a = 0; a < g.size(); ++a) {
      const ConvexPolytope& p = cells[a].polytope;
      expect_well_formed(p, "lattice subset cell");
      sum += p.volume();
      for (const Vec3& v : p.vertices) {
        for (std::size_t b = 0; b < g.size(); ++b) {
          if (b == a) continue;
          EXPECT_LE(bisector(g[a].position, g[b].position).signed_distance(v), 1e-9);
        }
      }
      std::vector<int> reference;
      for (std::size_t b = 0; b < g.size(); ++b) {
        if (b == a) continue;
        const double w = brute_force_face_width(q, g, a, b);
        if (w > 1e-9) reference.push_back(g[b].id);
        // A bisector that meets the cell but makes no face: an edge or vertex contact.
        if (w <= 1e-9) {
          const HalfSpace h = bisector(g[a].position, g[b].position);
          bool touches = false;
          for (const Vec3& v : p.vertices)
            touches = touches || std::abs(h.signed_distance(v)) < 1e-9;
          if (touches) ++zero_area_contacts;
        }
      }
      EXPECT_EQ(cells[a].neighbours, reference) << "trial " << trial << " cell " << a;
      for (std::size_t f = 0; f < p.faces.size(); ++f) EXPECT_GT(p.face_area(f), 1e-3);
    }
    EXPECT_NEAR(sum, q.volume(), 1e-12 * q.volume()) << "trial " << trial;
  }
  EXPECT_GT(zero_area_contacts, 0u);
  std::cout << "[lattice subsets] zero-area contacts correctly not neighbours: "
            << zero_area_contacts << "\n";
}

TEST(Voronoi, FarNeighbourBeyondTheTenNearestIsFound) {
  // Ten generators crowd one side of p_0 (at distance sqrt(10)); the only generator on the
  // other side is the 11th nearest (distance 30), yet its bisector x = 35 bounds the cell.
  const Box q{{0, 0, 0}, {100, 100, 100}};
  std::vector<Generator> g = {{0, {50, 50, 50}}};
  for (int k = 0; k < 10; ++k) {
    const double t = 2.0 * 3.14159265358979 * k / 10.0;
    g.push_back({k + 1, {53, 50 + std::cos(t), 50 + std::sin(t)}});
  }
  g.push_back({11, {20, 50, 50}});
  const auto others = all_but(g, 0);
  const VoronoiCell all = voronoi_cell(q, g[0].position, 0, others);
  const std::vector<Generator> ten(others.begin(), others.begin() + 10);
  const VoronoiCell nearest = voronoi_cell(q, g[0].position, 0, ten);

  EXPECT_EQ(all.neighbours, brute_force_neighbours(q, g, 0));
  EXPECT_TRUE(std::binary_search(all.neighbours.begin(), all.neighbours.end(), 11));
  EXPECT_FALSE(std::binary_search(nearest.neighbours.begin(), nearest.neighbours.end(), 11));
  EXPECT_GT(brute_force_face_area(q, g, 0, 11), 100.0);
  // Ten nearest only: the cell reaches x = 0; all generators: it stops at x = 35.
  double min_x_all = 1e9, min_x_ten = 1e9;
  for (const Vec3& v : all.polytope.vertices) min_x_all = std::min(min_x_all, v.x());
  for (const Vec3& v : nearest.polytope.vertices) min_x_ten = std::min(min_x_ten, v.x());
  EXPECT_NEAR(min_x_all, 35.0, 1e-9);
  EXPECT_NEAR(min_x_ten, 0.0, 1e-9);
  EXPECT_GT(nearest.polytope.volume() - all.polytope.volume(), 1.0);
  // The other cells' volumes add up with the complete one to |Q|.
  double sum = 0.0;
  for (const auto& c : all_cells(q, g)) sum += c.polytope.volume();
  EXPECT_NEAR(sum, q.volume(), 1e-9 * q.volume());
}

TEST(Voronoi, CoincidentPairSplitsAlongX) {
  const Box q{{0, 0, 0}, {2, 2, 2}};
  const std::vector<Generator> g = {{7, {1, 1, 1}}, {3, {1, 1, 1 + 4e-10}}};
  const auto cells = all_cells(q, g);
  // Lower id 3 keeps x <= 1.
  EXPECT_NEAR(cells[1].polytope.volume(), 4.0, 1e-12);
  EXPECT_LT((cells[1].polytope.centroid() - Vec3(0.5, 1, 1)).norm(), 1e-12);
  EXPECT_NEAR(cells[0].polytope.volume(), 4.0, 1e-12);
  EXPECT_LT((cells[0].polytope.centroid() - Vec3(1.5, 1, 1)).norm(), 1e-12);
  EXPECT_EQ(cells[0].neighbours, std::vector<int>{3});
  EXPECT_EQ(cells[1].neighbours, std::vector<int>{7});
  EXPECT_EQ(cells[0].status, CellStatus::kOk);
}

TEST(Voronoi, CoincidentGroupsPartitionTheSpaceAroundThePoint) {
  const Box q{{0, 0, 0}, {2, 2, 2}};
  // Three: rank 0 keeps x <= 1, y <= 1; rank 1 keeps x >= 1; rank 2 keeps x <= 1, y >= 1.
  {
    const std::vector<Generator> g = {{1, {1, 1, 1}}, {2, {1, 1, 1}}, {3, {1, 1, 1}}};
    const auto cells = all_cells(q, g);
    EXPECT_NEAR(cells[0].polytope.volume(), 2.0, 1e-12);
    EXPECT_LT((cells[0].polytope.centroid() - Vec3(0.5, 0.5, 1)).norm(), 1e-12);
    EXPECT_NEAR(cells[1].polytope.volume(), 4.0, 1e-12);
    EXPECT_NEAR(cells[2].polytope.volume(), 2.0, 1e-12);
    EXPECT_LT((cells[2].polytope.centroid() - Vec3(0.5, 1.5, 1)).norm(), 1e-12);
    EXPECT_EQ(cells[0].neighbours, (std::vector<int>{2, 3}));
  }
  // Nine: ranks 0..7 get the eight octants (volume 1 each), rank 8 an empty cell.
  {
    std::vector<Generator> g;
    for (int k = 0; k < 9; ++k) g.push_back({10 + k, {1, 1, 1}});
    const auto cells = all_cells(q, g);
    std::set<std::array<int, 3>> octants;
    for (int k = 0; k < 8; ++k) {
      const ConvexPolytope& p = cells[static_cast<std::size_t>(k)].polytope;
      EXPECT_NEAR(p.volume(), 1.0, 1e-12);
      const Vec3 c = p.centroid();
      EXPECT_NEAR((c - Vec3(1, 1, 1)).cwiseAbs().maxCoeff(), 0.5, 1e-12);
      octants.insert({c.x() > 1, c.y() > 1, c.z() > 1});
      EXPECT_EQ(cells[static_cast<std::size_t>(k)].neighbours.size(), 3u);
    }
    EXPECT_EQ(octants.size(), 8u);
    EXPECT_EQ(cells[8].status, CellStatus::kEmpty);
    EXPECT_TRUE(cells[8].polytope.empty());
    EXPECT_TRUE(cells[8].neighbours.empty());
  }
}

TEST(Voronoi, CoincidentOthersShareTheirFace) {
  // p_0 below the plane y = 1; generators 1 and 2 coincide above it. Their common bisector face
  // y = 1 is split by their tie plane x = 1 (id 1 keeps x <= 1), so both are neighbours of 0.
  const Box q{{0, 0, 0}, {2, 2, 2}};
  const std::vector<Generator> g = {{0, {1, 0.5, 1}}, {1, {1, 1.5, 1}}, {2, {1 + 3e-10, 1.5, 1}}};
  const auto cells = all_cells(q, g);
  EXPECT_NEAR(cells[0].polytope.volume(), 4.0, 1e-12);
  EXPECT_EQ(cells[0].neighbours, (std::vector<int>{1, 2}));
  EXPECT_NEAR(cells[1].polytope.volume(), 2.0, 1e-9);
  EXPECT_NEAR(cells[2].polytope.volume(), 2.0, 1e-9);
  EXPECT_EQ(cells[1].neighbours, (std::vector<int>{0, 2}));
  EXPECT_EQ(cells[2].neighbours, (std::vector<int>{0, 1}));
  // Moved so the tie plane x = 3 misses the face: only id 1 (the x <= 3 side) touches it, though
  // id 2 (slightly nearer) is the one clipped; the face is attributed to id 1.
  const std::vector<Generator> h = {{0, {1, 0.5, 1}}, {2, {3 - 4e-10, 1.5, 1}}, {1, {3, 1.5, 1}}};
  const auto shifted = voronoi_cell(q, h[0].position, 0, all_but(h, 0));
  EXPECT_EQ(shifted.neighbours, std::vector<int>{1});
  EXPECT_EQ(shifted.polytope.neighbour_ids(), std::vector<int>{1});
}

TEST(Voronoi, GeneratorOnTheBoundaryOfQ) {
  const Box q{{0, 0, 0}, {2, 1, 1}};
  const std::vector<Generator> face = {{0, {0, 0.5, 0.5}}, {1, {1, 0.5, 0.5}}};
  const auto a = all_cells(q, face);
  EXPECT_EQ(a[0].status, CellStatus::kOk);
  EXPECT_NEAR(a[0].polytope.volume(), 0.5, 1e-12);
  EXPECT_NEAR(a[1].polytope.volume(), 1.5, 1e-12);
  EXPECT_TRUE(a[0].polytope.contains(face[0].position));
  // At a corner, with the partner at the opposite corner: the bisector through the centre
  // halves the box by central symmetry.
  const std::vector<Generator> corner = {{0, {0, 0, 0}}, {1, {2, 1, 1}}};
  const auto b = all_cells(q, corner);
  EXPECT_EQ(b[0].status, CellStatus::kOk);
  EXPECT_NEAR(b[0].polytope.volume(), 1.0, 1e-12);
  EXPECT_NEAR(b[1].polytope.volume(), 1.0, 1e-12);
  EXPECT_TRUE(b[0].polytope.contains(corner[0].position));
  EXPECT_EQ(b[0].neighbours, std::vector<int>{1});
}

TEST(Voronoi, GeneratorOutsideQ) {
  const Box q{{0, 0, 0}, {1, 1, 1}};
  // Non-empty: the slab 0.85 <= x <= 1 is closer to (1.2, .5, .5) than to (.5, .5, .5).
  const std::vector<Generator> near = {{0, {1.2, 0.5, 0.5}}, {1, {0.5, 0.5, 0.5}}};
  const auto a = all_cells(q, near);
  EXPECT_EQ(a[0].status, CellStatus::kOutsideRegion);
  EXPECT_NEAR(a[0].polytope.volume(), 0.15, 1e-12);
  EXPECT_FALSE(a[0].polytope.contains(near[0].position));
  EXPECT_EQ(a[0].neighbours, std::vector<int>{1});
  EXPECT_NEAR(a[1].polytope.volume(), 0.85, 1e-12);
  // Empty: the bisector x = 2.75 leaves all of Q to the other generator.
  const std::vector<Generator> far = {{0, {5, 0.5, 0.5}}, {1, {0.5, 0.5, 0.5}}};
  const auto b = all_cells(q, far);
  EXPECT_EQ(b[0].status, CellStatus::kEmpty);
  EXPECT_TRUE(b[0].polytope.empty());
  EXPECT_TRUE(b[0].neighbours.empty());
  EXPECT_NEAR(b[1].polytope.volume(), 1.0, 1e-12);
  EXPECT_TRUE(b[1].neighbours.empty());  // the empty cell is nobody's neighbour
  // Alone: the whole of Q.
  const VoronoiCell alone = voronoi_cell(q, Vec3(-3, 0, 0), 0, {});
  EXPECT_EQ(alone.status, CellStatus::kOutsideRegion);
  EXPECT_NEAR(alone.polytope.volume(), 1.0, 1e-12);
}

TEST(Voronoi, BadInputThrowsNamingTheValue) {
  const Box q;
  const std::vector<Generator> self_inside = {{4, {1, 1, 1}}};
  try {
    (void)voronoi_cell(q, Vec3(2, 2, 2), 4, self_inside);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("self_id 4"), std::string::npos) << e.what();
  }
  const std::vector<Generator> twice = {{1, {1, 1, 1}}, {1, {3, 1, 1}}};
  try {
    (void)voronoi_cell(q, Vec3(2, 2, 2), 0, twice);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("id 1 twice"), std::string::npos) << e.what();
  }
  const std::vector<Generator> nan = {{1, {std::nan(""), 1, 1}}};
  EXPECT_THROW((void)voronoi_cell(q, Vec3(2, 2, 2), 0, nan), InputError);
  EXPECT_THROW((void)voronoi_cell(Box{{0, 0, 0}, {0, 1, 1}}, Vec3(0, 0, 0), 0, {}), InputError);
}

}  // namespace
}  // namespace uavinspect
