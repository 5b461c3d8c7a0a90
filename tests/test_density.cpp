// Tests of the Gaussian density (eq. (12)) and its cell integrals (eqs. (9), (11)) against
// analytic answers (erf products over boxes) and an independent semi-analytic reference for a box
// cut by a plane (exact 1-D integral along x, composite Gauss-Legendre over y, z).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "uavinspect/density.hpp"

namespace uavinspect {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Independent references.

// erf(b) - erf(a) without cancellation when both are in the same tail.
double erf_diff(double a, double b) {
  if (a >= 0.0) return std::erfc(a) - std::erfc(b);
  if (b <= 0.0) return std::erfc(-b) - std::erfc(-a);
  return std::erf(b) - std::erf(a);
}

// J_k = int_a^b u^k exp(-beta u^2) du, k = 0, 1, 2.
struct Moments1D {
  double j0, j1, j2;
};
Moments1D gauss_moments(double a, double b, double beta) {
  const double sb = std::sqrt(beta);
  const double j0 = 0.5 * std::sqrt(kPi / beta) * erf_diff(sb * a, sb * b);
  const double ea = std::exp(-beta * a * a), eb = std::exp(-beta * b * b);
  const double j1 = (ea - eb) / (2.0 * beta);
  // int u^2 e^{-beta u^2} = [-u e^{-beta u^2} / (2 beta)]_a^b + J0 / (2 beta)
  const double j2 = (a * ea - b * eb) / (2.0 * beta) + j0 / (2.0 * beta);
  return {j0, j1, j2};
}

struct Reference {
  double mass = 0.0;
  Vec3 first = Vec3::Zero();
  double cost = 0.0;
};

// Exact integrals over an axis-aligned box: each Gaussian separates into 1-D factors.
Reference box_reference(const Box& box, const GaussianField& f, const Vec3& p) {
  Reference r;
  for (std::size_t l = 0; l < f.centers.size(); ++l) {
    const Vec3& c = f.centers[l];
    std::array<Moments1D, 3> m;
    for (int i = 0; i < 3; ++i) m[i] = gauss_moments(box.lo[i] - c[i], box.hi[i] - c[i], f.beta);
    const double w = f.alpha * f.weights[l];
    const double mass = m[0].j0 * m[1].j0 * m[2].j0;
    r.mass += w * mass;
    double cost = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double others = mass / m[i].j0;
      // int x_i phi = (c_i J0 + J1) * others; int (x_i - p_i)^2 phi with x - p = u + (c - p).
      r.first[i] += w * (c[i] * m[i].j0 + m[i].j1) * others;
      const double d = c[i] - p[i];
      cost += (m[i].j2 + 2.0 * d * m[i].j1 + d * d * m[i].j0) * others;
    }
    r.cost += w * 0.5 * cost;
  }
  return r;
}

// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n), w.resize(n);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    x[i] = t;
    w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
  }
}

// Integrals over {q in box : side * (n . q - offset) <= 0}, n.x() > 0, side = +-1: exact in x
// between the box face and the plane, composite Gauss-Legendre (panels^2 panels, 5 points
// each way) over y and z. Independent of any tetrahedron.
Reference halfbox_reference(const Box& box, const Vec3& n, double offset, double side,
                            const GaussianField& f, const Vec3& p, int panels) {
  std::vector<double> gx, gw;
  gauss_legendre(5, gx, gw);
  Reference r;
  const double hy = (box.hi.y() - box.lo.y()) / panels, hz = (box.hi.z() - box.lo.z()) / panels;
  for (int py = 0; py < panels; ++py) {
    for (int iy = 0; iy < 5; ++iy) {
      const double y = box.lo.y() + hy * (py + 0.5 * (gx[iy] + 1.0));
      for (int pz = 0; pz < panels; ++pz) {
        for (int iz = 0; iz < 5; ++iz) {
          const double z = box.lo.z() + hz * (pz + 0.5 * (gx[iz] + 1.0));
          const double weight = 0.25 * hy * hz * gw[iy] * gw[iz];
          const double xp = (offset - n.y() * y - n.z() * z) / n.x();
          double x0 = box.lo.x(), x1 = box.hi.x();
          if (side > 0) x1 = std::min(x1, xp); else x0 = std::max(x0, xp);
          if (x1 <= x0) continue;
          for (std::size_t l = 0; l < f.centers.size(); ++l) {
            const Vec3& c = f.centers[l];
            const double eyz = f.alpha * f.weights[l] *
                               std::exp(-f.beta * ((y - c.y()) * (y - c.y()) +
                                                   (z - c.z()) * (z - c.z())));
            const Moments1D m = gauss_moments(x0 - c.x(), x1 - c.x(), f.beta);
            const double mass = weight * eyz * m.j0;
            r.mass += mass;
            r.first += Vec3(weight * eyz * (c.x() * m.j0 + m.j1), y * mass, z * mass);
            const double d = c.x() - p.x();
            r.cost += 0.5 * weight * eyz *
                      ((m.j2 + 2.0 * d * m.j1 + d * d * m.j0) +
                       ((y - p.y()) * (y - p.y()) + (z - p.z()) * (z - p.z())) * m.j0);
          }
        }
      }
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Hand-made tetrahedra (independent of polytope.cpp).

// The 6 tetrahedra of a box along its main diagonal lo -> hi (one per axis order).
std::vector<Tetrahedron> box_tetrahedra(const Box& b) {
  std::vector<Tetrahedron> out;
  std::array<int, 3> axes = {0, 1, 2};
  do {
    Vec3 v = b.lo;
    Tetrahedron t;
    t[0] = v;
    for (int k = 0; k < 3; ++k) {
      v[axes[k]] = b.hi[axes[k]];
      t[k + 1] = v;
    }
    out.push_back(t);
  } while (std::next_permutation(axes.begin(), axes.end()));
  return out;
}

// The prism with triangles (a0, a1, a2) and (b0, b1, b2), ai joined to bi, as 3 tetrahedra.
void add_prism(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b,
               std::vector<Tetrahedron>& out) {
  out.push_back({a[0], a[1], a[2], b[0]});
  out.push_back({a[1], a[2], b[0], b[1]});
  out.push_back({a[2], b[0], b[1], b[2]});
}

// Part of tetrahedron t with n . x <= offset, as tetrahedra.
void clip_tetrahedron(const Tetrahedron& t, const Vec3& n, double offset,
                      std::vector<Tetrahedron>& out) {
  std::vector<int> in, outside;
  std::array<double, 4> s;
  for (int i = 0; i < 4; ++i) {
    s[i] = n.dot(t[i]) - offset;
    (s[i] <= 0.0 ? in : outside).push_back(i);
  }
  auto cut = [&](int i, int j) { return Vec3(t[i] + s[i] / (s[i] - s[j]) * (t[j] - t[i])); };
  if (in.size() == 4) {
    out.push_back(t);
  } else if (in.size() == 1) {
    const int a = in[0];
    out.push_back({t[a], cut(a, outside[0]), cut(a, outside[1]), cut(a, outside[2])});
  } else if (in.size() == 3) {
    const int d = outside[0];
    add_prism({t[in[0]], t[in[1]], t[in[2]]}, {cut(in[0], d), cut(in[1], d), cut(in[2], d)}, out);
  } else if (in.size() == 2) {
    const int a = in[0], b = in[1], c = outside[0], d = outside[1];
    add_prism({t[a], cut(a, c), cut(a, d)}, {t[b], cut(b, c), cut(b, d)}, out);
  }
}

double volume_of(const std::vector<Tetrahedron>& tets) {
  double v = 0.0;
  for (const auto& t : tets) v += std::abs((t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0]))) / 6;
  return v;
}

Vec3 centroid_of(const std::vector<Tetrahedron>& tets) {
  Vec3 c = Vec3::Zero();
  double v = 0.0;
  for (const auto& t : tets) {
    const double vt = std::abs((t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0]))) / 6;
    c += vt * 0.25 * (t[0] + t[1] + t[2] + t[3]);
    v += vt;
  }
  return c / v;
}

double diameter_of(const std::vector<Tetrahedron>& tets) {
  double d = 0.0;
  for (const auto& s : tets)
    for (const auto& t : tets)
      for (const Vec3& a : s)
        for (const Vec3& b : t) d = std::max(d, (a - b).norm());
  return d;
}

// ---------------------------------------------------------------------------------------------
// Comparison with the stated tolerances; the measured errors are printed for the record.

void expect_close(const CellIntegrals& got, const Reference& ref, double diameter,
                  const char* what, double mass_tol = 1e-3, double centroid_tol = 1e-3) {
  const double em = std::abs(got.mass - ref.mass) / ref.mass;
  const Vec3 c_ref = ref.first / ref.mass;
  const double ec = (got.centroid(Vec3::Zero()) - c_ref).norm() / diameter;
  const double eh = std::abs(got.cost - ref.cost) / ref.cost;
  std::cout << "[density] " << what << ": M = " << got.mass << " (ref " << ref.mass
            << "), rel err M " << em << ", |dC|/diam " << ec << ", rel err H " << eh
            << ", est err " << got.error_estimate << ", points " << got.points << ", exp "
            << got.kernel_evaluations << "\n";
  EXPECT_LT(em, mass_tol) << what;
  EXPECT_LT(ec, centroid_tol) << what;
  EXPECT_LT(eh, mass_tol) << what;
  // The error estimate bounds the actual mass error (slack: the reference's own error).
  EXPECT_LE(std::abs(got.mass - ref.mass), got.error_estimate + 1e-9 * ref.mass) << what;
}

const Box kBox{Vec3(0, 0, 0), Vec3(60, 50, 30)};

// Gaussians inside, near faces (inside and outside), near a corner, and far away.
GaussianField mixed_field() {
  GaussianField f;
  f.centers = {Vec3(20, 25, 15), Vec3(59, 10, 5),  Vec3(62, 40, 15), Vec3(-5, -5, 33),
               Vec3(30, 49.5, 1), Vec3(10, 10, 10), Vec3(150, 25, 15), Vec3(45, 35, 25)};
  f.weights = {1.0, 1.0, 1.0, 1.0, 0.5, 0.0, 1.0, 1.0};
  return f;
}

// Only Gaussians about 60 m outside the box: M ~ 5e-9, 6e-13 of one Gaussian's mass.
GaussianField far_field() {
  GaussianField f;
  f.centers = {Vec3(120, 25, 15), Vec3(-58, 10, 20), Vec3(100, 95, 5)};
  f.weights = {1.0, 1.0, 1.0};
  return f;
}

// The default abs_tol (1e-12 m^3) lets a cell of mass M ~ 1e-9 stop at 1e-12 / M ~ 1e-3 relative;
// the accuracy requirement for nearly empty cells is checked with a lower floor.
IntegrationOptions tight_floor() {
  IntegrationOptions o;
  o.abs_tol = 1e-16;
  return o;
}

// ---------------------------------------------------------------------------------------------

TEST(TetrahedronRule, IntegratesAllMonomialsUpToDegreeFiveExactly) {
  // Mean of lam1^i lam2^j lam3^k lam4^l over a tetrahedron = i! j! k! l! 3! / (i+j+k+l+3)!.
  const auto& rule = tetrahedron_rule();
  ASSERT_EQ(rule.weights.size(), 14u);
  EXPECT_EQ(rule.degree, 5);
  auto fact = [](int n) { double r = 1; for (int i = 2; i <= n; ++i) r *= i; return r; };
  int checked = 0;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; i + j <= 6; ++j)
      for (int k = 0; i + j + k <= 6; ++k)
        for (int l = 0; i + j + k + l <= 6; ++l) {
          double q = 0.0;
          for (std::size_t n = 0; n < rule.weights.size(); ++n) {
            const auto& x = rule.nodes[n];
            q += rule.weights[n] * std::pow(x[0], i) * std::pow(x[1], j) * std::pow(x[2], k) *
                 std::pow(x[3], l);
          }
          const double exact = fact(i) * fact(j) * fact(k) * fact(l) * 6 / fact(i + j + k + l + 3);
          if (i + j + k + l <= 5) {
            EXPECT_NEAR(q, exact, 1e-15) << i << j << k << l;
            ++checked;
          }
        }
  EXPECT_EQ(checked, 126);  // monomials of degree <= 5 in 4 variables
  for (double w : rule.weights) EXPECT_GT(w, 0.0);
}

TEST(GaussianField, EvaluatesEquation12) {
  GaussianField f;
  f.centers = {Vec3(0, 0, 0), Vec3(3, 4, 0)};
  f.weights = {1.0, 0.5};
  f.alpha = 2.0;
  f.beta = 0.1;
  const Vec3 q(1, 1, 1);
  const double expected = 2.0 * (std::exp(-0.1 * 3) + 0.5 * std::exp(-0.1 * (4 + 9 + 1)));
  EXPECT_NEAR(f(q), expected, 1e-15);
  f.weights = {0.0, 0.0};
  EXPECT_EQ(f(q), 0.0);
}

TEST(GaussianField, RejectsMismatchedSizes) {
  GaussianField f;
  f.centers = {Vec3::Zero(), Vec3::Ones()};
  f.weights = {1.0};
  EXPECT_THROW(
      {
        try {
          (void)f(Vec3::Zero());
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("weights has 1 entries, centers has 2"),
                    std::string::npos);
          throw;
        }
      },
      InputError);
  EXPECT_THROW(integrate_tetrahedra(box_tetrahedra(kBox), f, Vec3::Zero()), InputError);
}

TEST(IntegrateCell, RejectsBadOptions) {
  const GaussianField f = mixed_field();
  const auto tets = box_tetrahedra(kBox);
  IntegrationOptions o;
  o.max_depth = 0;
  try {
    integrate_tetrahedra(tets, f, Vec3::Zero(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("IntegrationOptions.max_depth = 0"), std::string::npos);
  }
  o = {};
  o.rel_tol = -1;
  EXPECT_THROW(integrate_tetrahedra(tets, f, Vec3::Zero(), o), InputError);
  GaussianField g = f;
  g.beta = 0.0;
  try {
    integrate_tetrahedra(tets, g, Vec3::Zero());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GaussianField.beta = 0"), std::string::npos);
  }
}

TEST(IntegrateCell, SingleGaussianDeepInsideHasClosedFormMassCentroidAndCost) {
  // int alpha e^{-beta |u|^2} = alpha (pi/beta)^{3/2}; int |u|^2/2 alpha e^{-beta|u|^2}
  // = alpha/2 * 3 * (sqrt(pi)/(2 beta^{3/2})) (pi/beta) = alpha (pi/beta)^{3/2} 3/(4 beta).
  GaussianField f;
  f.centers = {Vec3(110, 95, 60)};
  f.weights = {1.0};
  f.alpha = 1.7;
  f.beta = 0.0075;
  const Box big{Vec3(0, 0, 0), Vec3(220, 200, 130)};  // >= 60 m = 8.5 sigma from every face
  IntegrationOptions o;
  o.rel_tol = 1e-8;  // the default 1e-5 targets less than the 1e-6 asserted here
  const CellIntegrals r = integrate_cell(make_box_polytope(big), f, f.centers[0], o);
  const double mass = f.alpha * std::pow(kPi / f.beta, 1.5);
  EXPECT_NEAR(r.mass / mass, 1.0, 1e-6);
  EXPECT_LT((r.centroid(Vec3::Zero()) - f.centers[0]).norm(), 1e-6 * big.diameter());
  EXPECT_NEAR(r.cost / (mass * 3.0 / (4.0 * f.beta)), 1.0, 1e-6);
  std::cout << "[density] deep Gaussian: rel err M " << std::abs(r.mass / mass - 1) << ", |dC| "
            << (r.centroid(Vec3::Zero()) - f.centers[0]).norm() << " m, rel err H "
            << std::abs(r.cost / (mass * 3.0 / (4.0 * f.beta)) - 1) << ", points " << r.points
            << "\n";
}

TEST(IntegrateCell, BoxWithMixedGaussiansMatchesErfProducts) {
  const GaussianField f = mixed_field();
  for (const Vec3& p : {kBox.center(), Vec3(0, 0, 0), Vec3(70, 20, 10)}) {
    const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, p);
    expect_close(r, box_reference(kBox, f, p), kBox.diameter(), "box, mixed Gaussians");
  }
}

TEST(IntegrateCell, NearlyEmptyBoxStillHasAnAccurateCentroid) {
  const GaussianField f = far_field();
  const Vec3 p = kBox.center();
  const Reference ref = box_reference(kBox, f, p);
  ASSERT_GT(ref.mass, 1e-12);
  ASSERT_LT(ref.mass, 1e-8);
  const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, p, tight_floor());
  expect_close(r, ref, kBox.diameter(), "box, Gaussians ~60 m outside");
}

TEST(IntegrateCell, NearlyEmptyBoxWithDefaultOptionsMeetsTheAbsoluteFloor) {
  const GaussianField f = far_field();
  const Reference ref = box_reference(kBox, f, kBox.center());
  const IntegrationOptions o;
  const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, kBox.center(), o);
  std::cout << "[density] nearly empty box, default options: |dM| " << std::abs(r.mass - ref.mass)
            << " (abs_tol " << o.abs_tol << "), points " << r.points << "\n";
  EXPECT_LT(std::abs(r.mass - ref.mass), o.abs_tol);
  expect_close(r, ref, kBox.diameter(), "box, Gaussians ~60 m outside, default options");
}

TEST(IntegrateTetrahedra, HandMadeBoxTetrahedraMatchErfProducts) {
  const GaussianField f = mixed_field();
  const Vec3 p(10, 40, 5);
  expect_close(integrate_tetrahedra(box_tetrahedra(kBox), f, p), box_reference(kBox, f, p),
               kBox.diameter(), "6 hand-made box tetrahedra");
}

TEST(IntegrateTetrahedra, BoxCutByAPlaneMatchesIndependentReferenceAndAddsUp) {
  const Vec3 n = Vec3(1.0, 0.4, -0.3).normalized();
  const double offset = n.dot(Vec3(30, 20, 12));
  std::vector<Tetrahedron> a, b;
  for (const auto& t : box_tetrahedra(kBox)) {
    clip_tetrahedron(t, n, offset, a);
    clip_tetrahedron(t, -n, -offset, b);
  }
  ASSERT_NEAR(volume_of(a) + volume_of(b), kBox.volume(), 1e-9 * kBox.volume());
  for (const GaussianField& f : {mixed_field(), far_field()}) {
    const Vec3 p(25, 30, 10);
    const CellIntegrals ra = integrate_tetrahedra(a, f, p, tight_floor());
    const CellIntegrals rb = integrate_tetrahedra(b, f, p, tight_floor());
    const Reference box = box_reference(kBox, f, p);
    EXPECT_NEAR((ra.mass + rb.mass) / box.mass, 1.0, 1e-3);
    EXPECT_LT(((ra.first_moment + rb.first_moment) / box.mass - box.first / box.mass).norm(),
              1e-3 * kBox.diameter());
    expect_close(ra, halfbox_reference(kBox, n, offset, 1.0, f, p, 100), diameter_of(a),
                 "half box n.q <= o");
    expect_close(rb, halfbox_reference(kBox, n, offset, -1.0, f, p, 100), diameter_of(b),
                 "half box n.q >= o");
  }
}

TEST(IntegrateCell, ClippedPolytopeMatchesIndependentReference) {
  // The same cut through polytope.cpp's clip() and tetrahedra(): the cell path end to end.
  const Vec3 n = Vec3(1.0, 0.4, -0.3).normalized();
  const double offset = n.dot(Vec3(30, 20, 12));
  const ConvexPolytope half = clip(make_box_polytope(kBox), HalfSpace{n, offset}, 3);
  ASSERT_FALSE(half.empty());
  for (const GaussianField& f : {mixed_field(), far_field()}) {
    const Vec3 p(25, 30, 10);
    expect_close(integrate_cell(half, f, p, tight_floor()),
                 halfbox_reference(kBox, n, offset, 1.0, f, p, 100), half.diameter(),
                 "clipped polytope");
  }
}

TEST(IntegrateTetrahedra, GaussiansNearACutFaceMatchIndependentReference) {
  // A few Gaussians within 2 m of the oblique face, on both sides of it.
  const Vec3 n = Vec3(0.8, -0.5, 0.33).normalized();
  const Vec3 on_plane(28, 22, 14);
  const double offset = n.dot(on_plane);
  GaussianField f;
  const Vec3 t1 = n.cross(Vec3::UnitZ()).normalized(), t2 = n.cross(t1);
  f.centers = {on_plane + 1.0 * n, on_plane - 1.5 * n + 6 * t1, on_plane + 0.2 * n - 8 * t2,
               on_plane - 0.5 * n + 10 * t1 + 5 * t2};
  f.weights = {1.0, 1.0, 0.7, 1.0};
  std::vector<Tetrahedron> a;
  for (const auto& t : box_tetrahedra(kBox)) clip_tetrahedron(t, n, offset, a);
  const Vec3 p(20, 30, 10);
  expect_close(integrate_tetrahedra(a, f, p), halfbox_reference(kBox, n, offset, 1.0, f, p, 100),
               diameter_of(a), "half box, Gaussians near the cut face");
}

TEST(IntegrateTetrahedra, UniformDensityGivesTheGeometricCentroid) {
  // A single Gaussian with tiny beta is constant to 1e-8 over the cell.
  GaussianField f;
  f.centers = {Vec3(500, -300, 200)};
  f.weights = {1.0};
  f.alpha = 2.0;
  f.beta = 1e-14;
  const Vec3 n = Vec3(1.0, 0.4, -0.3).normalized();
  std::vector<Tetrahedron> a;
  for (const auto& t : box_tetrahedra(kBox)) clip_tetrahedron(t, n, n.dot(Vec3(30, 20, 12)), a);
  const CellIntegrals r = integrate_tetrahedra(a, f, Vec3::Zero());
  EXPECT_NEAR(r.mass / (f.alpha * volume_of(a)), 1.0, 1e-6);
  EXPECT_LT((r.centroid(Vec3::Zero()) - centroid_of(a)).norm(), 1e-6 * diameter_of(a));
  const CellIntegrals rb = integrate_cell(make_box_polytope(kBox), f, Vec3::Zero());
  EXPECT_LT((rb.centroid(Vec3::Zero()) - kBox.center()).norm(), 1e-6 * kBox.diameter());
}

TEST(IntegrateCell, NarrowGaussiansBetweenNodesAreNotMissed) {
  // Regression: with sigma = 0.5 m and 1 m the first tetrahedra's nodes are tens of metres apart,
  // and a peak between them was invisible to |children - parent| (up to 2 of 3 peaks lost).
  for (double beta : {0.5, 2.0}) {
    GaussianField f;
    f.beta = beta;
    f.centers = {Vec3(17.3, 21.1, 13.7), Vec3(41.2, 8.9, 22.5), Vec3(33.3, 37.7, 9.1)};
    f.weights = {1.0, 1.0, 1.0};
    IntegrationOptions o;
    o.rel_tol = 1e-3;
    const Vec3 p = kBox.center();
    expect_close(integrate_cell(make_box_polytope(kBox), f, p, o), box_reference(kBox, f, p),
                 kBox.diameter(), beta < 1.0 ? "narrow Gaussians, beta 0.5" : "narrow, beta 2");
  }
}

TEST(IntegrateCell, ZeroWeightsGiveZeroMassAndTheFallbackCentroid) {
  GaussianField f = mixed_field();
  std::fill(f.weights.begin(), f.weights.end(), 0.0);
  const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, Vec3(1, 2, 3));
  EXPECT_EQ(r.mass, 0.0);
  EXPECT_EQ(r.first_moment, Vec3::Zero());
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_EQ(r.points, 0u);
  EXPECT_EQ(r.centroid(Vec3(7, 8, 9)), Vec3(7, 8, 9));
}

TEST(IntegrateCell, EmptyCellGivesZeros) {
  const CellIntegrals r = integrate_cell(ConvexPolytope{}, mixed_field(), Vec3::Zero());
  EXPECT_EQ(r.mass, 0.0);
  EXPECT_EQ(r.centroid(Vec3(1, 1, 1)), Vec3(1, 1, 1));
}

TEST(IntegrateCell, ExcludingHalfTheBoxHalvesASymmetricMass) {
  // A Gaussian at the box centre; the excluded half-space passes through the centre, so by point
  // symmetry exactly half the mass remains. Oblique, so it is not aligned with any subdivision.
  GaussianField f;
  f.centers = {kBox.center()};
  f.weights = {1.0};
  const Vec3 n = Vec3(1, 2, 3).normalized();
  const double offset = n.dot(kBox.center());
  const ExclusionFn exclude = [&](const std::vector<Vec3>& pts, std::vector<char>& out) {
    for (std::size_t k = 0; k < pts.size(); ++k) out[k] = n.dot(pts[k]) > offset;
  };
  IntegrationOptions o;
  o.exclude = &exclude;
  const Reference full = box_reference(kBox, f, kBox.center());
  const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, kBox.center(), o);
  const double err = std::abs(r.mass / (0.5 * full.mass) - 1.0);
  std::cout << "[density] exclusion of half a box: rel err M vs half the box " << err << "\n";
  EXPECT_LT(err, 1e-3);
  // Centroid and cost of the remaining half against the independent half-box reference.
  expect_close(r, halfbox_reference(kBox, n, offset, 1.0, f, kBox.center(), 100),
               kBox.diameter(), "box with half excluded");
}

TEST(IntegrateCell, TenThousandGaussiansMatchErfProducts) {
  // 10^4 Gaussians spread over the paper's 180 x 180 x 40 m region (deterministic lattice with a
  // multiplicative-hash jitter), integrated over one 60 x 60 x 40 m cell.
  GaussianField f;
  for (int i = 0; i < 10000; ++i) {
    const double u = std::fmod(i * 0.6180339887498949, 1.0);
    const double v = std::fmod(i * 0.7548776662466927, 1.0);
    const double w = std::fmod(i * 0.5698402909980532, 1.0);
    f.centers.emplace_back(180 * u, 180 * v, 40 * w);
    f.weights.push_back(i % 3 == 0 ? 0.0 : 1.0);
  }
  const Box cell{Vec3(60, 60, 0), Vec3(120, 120, 40)};
  const Vec3 p(75, 100, 20);
  const CellIntegrals r = integrate_cell(make_box_polytope(cell), f, p);
  expect_close(r, box_reference(cell, f, p), cell.diameter(), "10^4 Gaussians, one cell");
}

}  // namespace
}  // namespace uavinspect
