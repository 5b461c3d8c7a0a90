// Tests of the Gaussian density (eq. (12)) and its cell integrals (eqs. (9), (11)) against
// analytic answers (erf products over boxes, also rotated), an independent semi-analytic
// reference for a box cut by a plane (exact 1-D integral along x, composite Gauss-Legendre over
// y, z), additivity over partitions (Voronoi cells, cuts through a Gaussian's centre), and the
// two methods (semi-analytic, adaptive cubature) against each other.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "uavinspect/density/density.hpp"
#include "uavinspect/geometry/voronoi.hpp"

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
  const double j1 = beta * std::max(a * a, b * b) < 1.0
                        ? (std::expm1(-beta * a * a) - std::expm1(-beta * b * b)) / (2.0 * beta)
                        : (ea - eb) / (2.0 * beta);
  // int u^2 e^{-beta u^2} = [-u e^{-beta u^2} / (2 beta)]_a^b + J0 / (2 beta); for a Gaussian wide
  // against [a, b] the two terms cancel, and the Taylor series of e^{-beta u^2} is used.
  double j2 = (a * ea - b * eb) / (2.0 * beta) + j0 / (2.0 * beta);
  if (beta * std::max(a * a, b * b) < 0.1) {
    j2 = 0.0;
    double coef = 1.0;  // (-beta)^k / k!
    for (int k = 0; k < 25; ++k) {
      j2 += coef * (std::pow(b, 2 * k + 3) - std::pow(a, 2 * k + 3)) / (2 * k + 3);
      coef *= -beta / (k + 1);
    }
  }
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
          if (side > 0)
            x1 = std::min(x1, xp);
          else
            x0 = std::max(x0, xp);
          if (x1 <= x0) continue;
          for (std::size_t l = 0; l < f.centers.size(); ++l) {
            const Vec3& c = f.centers[l];
            const double eyz =
                f.alpha * f.weights[l] *
                std::exp(-f.beta * ((y - c.y()) * (y - c.y()) + (z - c.z()) * (z - c.z())));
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

void expect_close(const CellIntegrals& got, const Reference& ref, double diameter, const char* what,
                  double mass_tol = 1e-3, double centroid_tol = 1e-3) {
  const double em = std::abs(got.mass - ref.mass) / ref.mass;
  const Vec3 c_ref = ref.first / ref.mass;
  const double ec = (got.centroid(Vec3::Zero()) - c_ref).norm() / diameter;
  const double eh = std::abs(got.cost - ref.cost) / ref.cost;
  std::cout << "[density] " << what << ": M = " << got.mass << " (ref " << ref.mass
            << "), rel err M " << em << ", |dC|/diam " << ec << ", rel err H " << eh << ", est err "
            << got.error_estimate << ", points " << got.points << ", exp " << got.kernel_evaluations
            << "\n";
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
  f.centers = {Vec3(20, 25, 15),  Vec3(59, 10, 5),  Vec3(62, 40, 15),  Vec3(-5, -5, 33),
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
  auto fact = [](int n) {
    double r = 1;
    for (int i = 2; i <= n; ++i) r *= i;
    return r;
  };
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
  expect_close(r, halfbox_reference(kBox, n, offset, 1.0, f, kBox.center(), 100), kBox.diameter(),
               "box with half excluded");
}

// 10^4 Gaussians spread over the paper's 180 x 180 x 40 m region: a deterministic lattice with a
// multiplicative-hash jitter, every third one of weight 0.
GaussianField lattice_field_10k() {
  GaussianField f;
  for (int i = 0; i < 10000; ++i) {
    const double u = std::fmod(i * 0.6180339887498949, 1.0);
    const double v = std::fmod(i * 0.7548776662466927, 1.0);
    const double w = std::fmod(i * 0.5698402909980532, 1.0);
    f.centers.emplace_back(180 * u, 180 * v, 40 * w);
    f.weights.push_back(i % 3 == 0 ? 0.0 : 1.0);
  }
  return f;
}

TEST(IntegrateCell, TenThousandGaussiansMatchErfProducts) {
  // 10^4 Gaussians spread over the paper's 180 x 180 x 40 m region (deterministic lattice with a
  // multiplicative-hash jitter), integrated over one 60 x 60 x 40 m cell.
  const GaussianField f = lattice_field_10k();
  const Box cell{Vec3(60, 60, 0), Vec3(120, 120, 40)};
  const Vec3 p(75, 100, 20);
  const CellIntegrals r = integrate_cell(make_box_polytope(cell), f, p);
  expect_close(r, box_reference(cell, f, p), cell.diameter(), "10^4 Gaussians, one cell");
}

// ---------------------------------------------------------------------------------------------
// The semi-analytic method (IntegrationMethod::kAnalytic, the default without an exclusion).

IntegrationOptions analytic(double rel_tol = 1e-12) {
  IntegrationOptions o;
  o.method = IntegrationMethod::kAnalytic;
  o.rel_tol = rel_tol;
  return o;
}

// Adaptive cubature at a tight tolerance, as the reference for general polytopes.
IntegrationOptions tight_cubature() {
  IntegrationOptions o;
  o.method = IntegrationMethod::kCubature;
  o.rel_tol = 1e-7;
  o.abs_tol = 1e-16;
  o.max_depth = 12;
  o.max_points = 400'000'000;
  return o;
}

// One Gaussian of unit weight.
GaussianField single(const Vec3& c, double beta) {
  GaussianField f;
  f.centers = {c};
  f.weights = {1.0};
  f.beta = beta;
  return f;
}

// Centres on the box's faces, edges and vertices, just inside and outside them, with their foot
// points on edges and vertices of other faces, and far away.
std::vector<Vec3> boundary_centres(const Box& b, double beta) {
  const double sigma = 1.0 / std::sqrt(2.0 * beta);
  const Vec3 m = b.center(), lo = b.lo, hi = b.hi;
  return {m,
          Vec3(m.x(), m.y(), lo.z()),   // on a face
          Vec3(m.x(), lo.y(), lo.z()),  // on an edge
          lo,                           // on a vertex
          hi,
          Vec3(m.x(), m.y(), hi.z() + 1e-12),        // just outside a face
          Vec3(m.x(), m.y(), hi.z() - 1e-12),        // just inside
          Vec3(hi.x() + 1e-10, m.y(), lo.z()),       // just outside, next to an edge
          Vec3(hi.x() + 10.0, lo.y(), m.z()),        // foot point on an edge of the face x = hi
          Vec3(hi.x() + 7.0, hi.y() + 3.0, hi.z()),  // on a face plane, outside
          Vec3(lo.x() - 4.0, lo.y() - 4.0, lo.z() - 4.0),  // foot points on vertices
          Vec3(lo.x() + 0.5, m.y(), m.z()),                // near a face
          Vec3(hi.x() - 1.0, hi.y() - 0.7, m.z()),         // near an edge
          Vec3(lo.x() + 2.0, lo.y() + 1.0, hi.z() - 1.5),  // near a vertex
          Vec3(m.x(), hi.y() + 6.0 * sigma, m.z())};       // far outside (cutoff 7.5 sigma)
}

TEST(AnalyticCell, BoxWithGaussiansOnFacesEdgesAndVerticesMatchesErfProducts) {
  for (double beta : {0.0075, 0.05}) {
    for (const Vec3& c : boundary_centres(kBox, beta)) {
      const GaussianField f = single(c, beta);
      const Vec3 p(10, 40, 5);
      const Reference ref = box_reference(kBox, f, p);
      const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, p, analytic());
      const double em = std::abs(r.mass - ref.mass) / ref.mass;
      const double ec = (r.centroid(Vec3::Zero()) - ref.first / ref.mass).norm() / kBox.diameter();
      const double eh = std::abs(r.cost - ref.cost) / ref.cost;
      EXPECT_LT(em, 1e-10) << "beta " << beta << " c " << c.transpose();
      EXPECT_LT(ec, 1e-10) << "beta " << beta << " c " << c.transpose();
      EXPECT_LT(eh, 1e-10) << "beta " << beta << " c " << c.transpose();
    }
    GaussianField f = mixed_field();
    f.beta = beta;
    const Vec3 p = kBox.center();
    expect_close(integrate_cell(make_box_polytope(kBox), f, p, analytic()),
                 box_reference(kBox, f, p), kBox.diameter(), "analytic, box, mixed", 1e-10, 1e-10);
  }
  // Nearly zero mass (~6e-13 of one Gaussian): the cut is relative to each Gaussian's scale.
  const GaussianField far = far_field();
  expect_close(integrate_cell(make_box_polytope(kBox), far, kBox.center(), analytic()),
               box_reference(kBox, far, kBox.center()), kBox.diameter(),
               "analytic, box, Gaussians ~60 m outside", 1e-9, 1e-9);
}

// The box turned by `rot` about the origin: the same polytope in oblique position.
ConvexPolytope rotated_box(const Box& b, const Eigen::Matrix3d& rot) {
  ConvexPolytope p = make_box_polytope(b);
  for (Vec3& v : p.vertices) v = rot * v;
  for (PolytopeFace& f : p.faces) f.plane.normal = rot * f.plane.normal;  // offsets unchanged
  return p;
}

TEST(AnalyticCell, RotatedBoxMatchesErfProductsInTheBoxFrame) {
  // Oblique faces: centres put on faces, edges and vertices only up to rounding, so edge
  // distances d_e ~ 1e-15 m and h_F ~ 1e-15 m take the delta and singular paths.
  const Eigen::Matrix3d rot =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-0.3, Vec3::UnitX()))
          .toRotationMatrix();
  const ConvexPolytope cell = rotated_box(kBox, rot);
  for (double beta : {0.0075, 0.05}) {
    for (const Vec3& c : boundary_centres(kBox, beta)) {
      const Vec3 p(10, 40, 5);
      const GaussianField box_frame = single(c, beta);
      const GaussianField turned = single(rot * c, beta);
      const Reference ref = box_reference(kBox, box_frame, p);
      const CellIntegrals r = integrate_cell(cell, turned, rot * p, analytic());
      EXPECT_LT(std::abs(r.mass - ref.mass) / ref.mass, 1e-9) << "c " << c.transpose();
      EXPECT_LT(
          (rot.transpose() * r.first_moment - ref.first).norm() / (ref.mass * kBox.diameter()),
          1e-9)
          << "c " << c.transpose();
      EXPECT_LT(std::abs(r.cost - ref.cost) / ref.cost, 1e-9) << "c " << c.transpose();
    }
  }
}

// The box cut by `cuts` random planes through points of its middle part (kept non-empty).
ConvexPolytope random_polytope(const Box& b, int cuts, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ConvexPolytope p = make_box_polytope(b);
  for (int k = 0; k < cuts; ++k) {
    const Vec3 n = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const Vec3 x = b.lo + (b.hi - b.lo)
                              .cwiseProduct(Vec3(0.25 + 0.5 * u(rng), 0.25 + 0.5 * u(rng),
                                                 0.25 + 0.5 * u(rng)));
    ConvexPolytope q = clip(p, HalfSpace{n, n.dot(x)}, k);
    if (!q.empty()) p = std::move(q);
  }
  return p;
}

TEST(AnalyticCell, MatchesTheCubatureOnRandomPolytopes) {
  // 50 polytopes (a 70 x 60 x 40 m box cut by 1 to 6 random planes), each with Gaussians at
  // random places in and around it and on one of its vertices, edges and faces, and near a face.
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box box{Vec3(0, 0, 0), Vec3(70, 60, 40)};
  double worst_m = 0.0, worst_c = 0.0, worst_h = 0.0;
  for (int k = 0; k < 50; ++k) {
    const ConvexPolytope cell = random_polytope(box, 1 + k % 6, rng);
    ASSERT_FALSE(cell.empty());
    const PolytopeFace& face = cell.faces[k % cell.faces.size()];
    const Vec3 a = cell.vertices[face.vertices[0]], b = cell.vertices[face.vertices[1]];
    const Vec3 c = cell.vertices[face.vertices[2]];
    GaussianField f;
    f.beta = k % 2 == 0 ? 0.0075 : 0.05;
    for (int g = 0; g < 3; ++g) {
      f.centers.emplace_back(-15 + 100 * u(rng), -15 + 90 * u(rng), -15 + 70 * u(rng));
    }
    f.centers.push_back(a);                                            // on a vertex
    f.centers.push_back(0.5 * (a + b));                                // on an edge
    f.centers.push_back((a + b + c) / 3.0);                            // on a face
    f.centers.push_back((a + b + c) / 3.0 - 2.0 * face.plane.normal);  // near a face, inside
    f.weights.assign(f.centers.size(), 1.0);
    const Vec3 p = box.lo + (box.hi - box.lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const CellIntegrals fast = integrate_cell(cell, f, p, analytic());
    const CellIntegrals ref = integrate_cell(cell, f, p, tight_cubature());
    const double em = std::abs(fast.mass - ref.mass) / ref.mass;
    const double ec =
        (fast.centroid(Vec3::Zero()) - ref.centroid(Vec3::Zero())).norm() / cell.diameter();
    const double eh = std::abs(fast.cost - ref.cost) / ref.cost;
    EXPECT_LT(em, 1e-7) << "polytope " << k;
    EXPECT_LT(ec, 1e-7) << "polytope " << k;
    EXPECT_LT(eh, 1e-7) << "polytope " << k;
    worst_m = std::max(worst_m, em), worst_c = std::max(worst_c, ec),
    worst_h = std::max(worst_h, eh);
  }
  std::cout << "[density] analytic vs cubature (rel_tol 1e-7), 50 random polytopes: worst rel dM "
            << worst_m << ", |dC|/diam " << worst_c << ", rel dH " << worst_h << "\n";
}

TEST(AnalyticCell, VoronoiCellsOfRandomGeneratorsAddUpToTheBox) {
  // The cells of 12 random generators partition the paper's region; their integrals add up to
  // the box's erf products. Gaussians in and around the region, and on bisectors (the midpoint of
  // two generators is on the face the two cells may share, where h_F = 0 on both sides).
  const Box q;  // 180 x 180 x 40 m
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Generator> gens;
  for (int i = 0; i < 12; ++i) {
    gens.push_back({i, q.lo + q.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)))});
  }
  for (double beta : {0.0075, 0.05}) {
    GaussianField f;
    f.beta = beta;
    for (int l = 0; l < 40; ++l) {
      f.centers.push_back(Vec3(-20, -20, -10) +
                          Vec3(220, 220, 60).cwiseProduct(Vec3(u(rng), u(rng), u(rng))));
    }
    for (int i = 0; i + 1 < 12; ++i) {
      f.centers.push_back(0.5 * (gens[i].position + gens[i + 1].position));
    }
    f.weights.assign(f.centers.size(), 1.0);
    f.weights[3] = 0.5, f.weights[7] = 0.0;
    const Vec3 p(60, 100, 20);
    const Reference box = box_reference(q, f, p);
    for (double rel_tol : {1e-12, 1e-5}) {
      double mass = 0.0, cost = 0.0;
      Vec3 first = Vec3::Zero();
      for (int i = 0; i < 12; ++i) {
        std::vector<Generator> others;
        for (int j = 0; j < 12; ++j) {
          if (j != i) others.push_back(gens[j]);
        }
        const VoronoiCell cell = voronoi_cell(q, gens[i].position, i, others);
        const CellIntegrals r = integrate_cell(cell.polytope, f, p, analytic(rel_tol));
        mass += r.mass, first += r.first_moment, cost += r.cost;
      }
      const double em = std::abs(mass - box.mass) / box.mass;
      const double ec = (first - box.first).norm() / (box.mass * q.diameter());
      const double eh = std::abs(cost - box.cost) / box.cost;
      std::cout << "[density] 12 Voronoi cells vs box, beta " << beta << ", rel_tol " << rel_tol
                << ": rel dM " << em << ", |dF|/(M diam) " << ec << ", rel dH " << eh << "\n";
      const double tol = rel_tol < 1e-9 ? 1e-9 : rel_tol;
      EXPECT_LT(em, tol);
      EXPECT_LT(ec, tol);
      EXPECT_LT(eh, tol);
    }
  }
}

TEST(AnalyticCell, CentresOnObliqueEdgesAndVerticesOfACutBox) {
  // A plane through c cuts the box in two: c then lies on an edge of both halves (c on a box
  // face; dihedral angles not pi/2), on a vertex of both (c a box vertex), or inside a face of
  // both (c inside the box). The halves add up to the box's erf products.
  const Box b = kBox;
  struct Case {
    Vec3 c, n;
  };
  const std::vector<Case> cases = {
      {Vec3(30, 25, 0), Vec3(0.6, 0.0, 0.8)},      // on the face z = 0: an edge of both halves
      {Vec3(60, 20, 12), Vec3(1.0, 0.7, -0.4)},    // on the face x = 60
      {Vec3(0, 0, 0), Vec3(1.0, -0.8, 0.5)},       // a box vertex
      {Vec3(60, 50, 30), Vec3(-0.3, 1.0, -0.6)},   // another
      {Vec3(30, 0, 0), Vec3(0.5, 0.5, -0.7)},      // on a box edge
      {Vec3(25, 20, 12), Vec3(0.3, -0.5, 0.81)}};  // inside: a face of both halves
  for (double beta : {0.0075, 0.05}) {
    for (const Case& k : cases) {
      const Vec3 n = k.n.normalized();
      const HalfSpace h{n, n.dot(k.c)};
      const ConvexPolytope lower = clip(make_box_polytope(b), h, 0);
      const ConvexPolytope upper = clip(make_box_polytope(b), HalfSpace{-n, -h.offset}, 1);
      ASSERT_FALSE(lower.empty());
      ASSERT_FALSE(upper.empty());
      const GaussianField f = single(k.c, beta);
      const Vec3 p(20, 35, 8);
      const Reference ref = box_reference(b, f, p);
      const CellIntegrals a = integrate_cell(lower, f, p, analytic());
      const CellIntegrals c = integrate_cell(upper, f, p, analytic());
      EXPECT_LT(std::abs(a.mass + c.mass - ref.mass) / ref.mass, 1e-9) << k.c.transpose();
      EXPECT_LT((a.first_moment + c.first_moment - ref.first).norm() / (ref.mass * b.diameter()),
                1e-9)
          << k.c.transpose();
      EXPECT_LT(std::abs(a.cost + c.cost - ref.cost) / ref.cost, 1e-9) << k.c.transpose();
      // Each half against the cubature.
      const CellIntegrals ca = integrate_cell(lower, f, p, tight_cubature());
      EXPECT_LT(std::abs(a.mass - ca.mass) / ca.mass, 1e-7) << k.c.transpose();
      EXPECT_LT((a.centroid(Vec3::Zero()) - ca.centroid(Vec3::Zero())).norm() / b.diameter(), 1e-7)
          << k.c.transpose();
    }
  }
}

TEST(AnalyticCell, TinyEdgesAndThinFacesAreHarmless) {
  // A corner cut 1e-6 m deep leaves a triangle with edges of 1.2e-6 m; an edge cut 2e-9 m deep
  // leaves a face 4e-9 m wide (a contact clip() keeps; at 1e-9 m it would be a sliver). Either
  // changes the box's integrals by less than its volume times the density's maximum, < 1e-15.
  const Box b = kBox;
  const Vec3 n = Vec3(1, 1, 1).normalized();
  const ConvexPolytope corner = clip(make_box_polytope(b), HalfSpace{n, n.dot(b.hi) - 1e-6}, 0);
  const Vec3 m = Vec3(1, 0, 1).normalized();
  const ConvexPolytope edge = clip(make_box_polytope(b), HalfSpace{m, m.dot(b.hi) - 2e-9}, 1);
  ASSERT_EQ(corner.faces.size(), 7u);
  ASSERT_EQ(edge.faces.size(), 7u);
  double thinnest = 1e9;
  for (std::size_t k = 0; k < edge.faces.size(); ++k) {
    thinnest = std::min(thinnest, edge.face_area(k));
  }
  EXPECT_LT(thinnest, 1e-6);  // 50 m x 4e-9 m
  for (double beta : {0.0075, 0.05}) {
    for (const Vec3& c : {Vec3(59, 49, 29), Vec3(60, 50, 30), Vec3(60, 25, 30),
                          Vec3(59.9, 10, 29.9), Vec3(62, 25, 32), Vec3(30, 25, 15)}) {
      const GaussianField f = single(c, beta);
      const Vec3 p(20, 20, 20);
      const Reference full = box_reference(b, f, p);
      for (const ConvexPolytope* cell : {&corner, &edge}) {
        const CellIntegrals r = integrate_cell(*cell, f, p, analytic());
        EXPECT_LT(std::abs(r.mass - full.mass), 1e-10 * full.mass + 1e-15) << c.transpose();
        EXPECT_LT((r.first_moment - full.first).norm(), 1e-10 * full.mass * b.diameter() + 1e-13)
            << c.transpose();
        EXPECT_LT(std::abs(r.cost - full.cost), 1e-10 * full.cost + 1e-12) << c.transpose();
      }
    }
  }
}

TEST(AnalyticCell, MeetsTheRequestedToleranceAndItsErrorEstimate) {
  // rel_tol drives the analytic quadrature too: the error stays below it (and below the
  // estimate), and the node count falls as it loosens.
  const GaussianField f = mixed_field();
  const Vec3 p(10, 40, 5);
  const Reference ref = box_reference(kBox, f, p);
  std::size_t previous = 0;
  for (double rel_tol : {1e-12, 1e-8, 1e-5, 1e-3}) {
    const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, p, analytic(rel_tol));
    const double em = std::abs(r.mass - ref.mass) / ref.mass;
    std::cout << "[density] analytic, rel_tol " << rel_tol << ": rel err M " << em << ", est "
              << r.error_estimate / ref.mass << ", nodes " << r.points << "\n";
    EXPECT_LT(em, rel_tol);
    EXPECT_LT((r.centroid(Vec3::Zero()) - ref.first / ref.mass).norm(), rel_tol * kBox.diameter());
    EXPECT_LT(std::abs(r.cost - ref.cost) / ref.cost, rel_tol);
    EXPECT_LE(std::abs(r.mass - ref.mass), r.error_estimate + 1e-13 * ref.mass);
    if (previous != 0) {
      EXPECT_LT(r.points, previous);
    }
    previous = r.points;
  }
}

TEST(AnalyticCell, GaussiansWiderThanTheCellStayAccurate) {
  // sigma up to 10^4 cell diameters: the analytic terms cancel in rounding as (sigma / D)^3.5,
  // and past the limit set by rel_tol the cubature takes over.
  const double diameter = kBox.diameter();
  for (double ratio : {1.0, 10.0, 100.0, 1e4}) {
    for (double rel_tol : {1e-3, 1e-8}) {
      const double sigma = ratio * diameter;
      GaussianField f = mixed_field();
      f.beta = 1.0 / (2.0 * sigma * sigma);
      const Vec3 p(10, 40, 5);
      const Reference ref = box_reference(kBox, f, p);
      const CellIntegrals r = integrate_cell(make_box_polytope(kBox), f, p, analytic(rel_tol));
      EXPECT_LT(std::abs(r.mass - ref.mass) / ref.mass, rel_tol) << ratio;
      EXPECT_LT((r.centroid(Vec3::Zero()) - ref.first / ref.mass).norm(), rel_tol * diameter)
          << ratio;
      EXPECT_LT(std::abs(r.cost - ref.cost) / ref.cost, rel_tol) << ratio;
    }
  }
}

// The tail cut (IntegrationOptions::tail_tol) on the 10^4 Gaussians of the test above: the
// skipped mass is at most tail_tol |M| against the exact erf products, the error estimate covers
// it, fewer nodes are used, and a negative tail_tol is refused.
TEST(AnalyticCell, TailCutSkipsAtMostItsShareOfTheMass) {
  const GaussianField f = lattice_field_10k();
  const Box box{Vec3(60, 60, 0), Vec3(120, 120, 40)};
  const Vec3 p(75, 100, 20);
  const Reference ref = box_reference(box, f, p);
  IntegrationOptions o = analytic(1e-3);
  const CellIntegrals all = integrate_cell(make_box_polytope(box), f, p, o);
  for (double tail : {1e-6, 1e-4, 1e-2}) {
    o.tail_tol = tail;
    const CellIntegrals r = integrate_cell(make_box_polytope(box), f, p, o);
    const double em = std::abs(r.mass - ref.mass) / ref.mass;
    const double ec = (r.centroid(Vec3::Zero()) - ref.first / ref.mass).norm() / box.diameter();
    // The analytic method's own error at rel_tol 1e-3 is ~1e-8 (density.hpp): tail + 1e-6.
    EXPECT_LT(em, tail + 1e-6) << "tail_tol " << tail;
    EXPECT_LT(ec, tail + 1e-6) << "tail_tol " << tail;
    EXPECT_GE(r.error_estimate, std::abs(r.mass - ref.mass)) << "tail_tol " << tail;
    EXPECT_LE(r.points, all.points) << "tail_tol " << tail;
  }
  o.tail_tol = -1.0;
  EXPECT_THROW(integrate_cell(make_box_polytope(box), f, p, o), InputError);
}

TEST(AnalyticCell, IsTheDefaultWithoutExclusionAndRejectsOne) {
  const GaussianField f = mixed_field();
  const ConvexPolytope cell = make_box_polytope(kBox);
  IntegrationOptions o = analytic(1e-5);
  const CellIntegrals forced = integrate_cell(cell, f, Vec3::Zero(), o);
  o.method = IntegrationMethod::kAuto;
  const CellIntegrals automatic = integrate_cell(cell, f, Vec3::Zero(), o);
  EXPECT_EQ(forced.mass, automatic.mass);
  EXPECT_EQ(forced.points, automatic.points);
  const ExclusionFn none = [](const std::vector<Vec3>&, std::vector<char>&) {};
  o.method = IntegrationMethod::kAnalytic;
  o.exclude = &none;
  try {
    integrate_cell(cell, f, Vec3::Zero(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("IntegrationOptions.method = kAnalytic"),
              std::string::npos);
  }
  // kAuto with an exclusion is the cubature, which with an exclusion that excludes nothing
  // agrees with the analytic value to its tolerance.
  o.method = IntegrationMethod::kAuto;
  const CellIntegrals cubature = integrate_cell(cell, f, Vec3::Zero(), o);
  EXPECT_NEAR(cubature.mass / forced.mass, 1.0, 1e-4);
}

TEST(AnalyticTetrahedra, TetrahedraOfABoxAndOfACutBoxMatchTheReferences) {
  // integrate_tetrahedra with kAnalytic integrates every tetrahedron as a polytope.
  const GaussianField f = mixed_field();
  const Vec3 p(10, 40, 5);
  expect_close(integrate_tetrahedra(box_tetrahedra(kBox), f, p, analytic()),
               box_reference(kBox, f, p), kBox.diameter(), "analytic, 6 box tetrahedra", 1e-10,
               1e-10);
  const Vec3 n = Vec3(1.0, 0.4, -0.3).normalized();
  const double offset = n.dot(Vec3(30, 20, 12));
  std::vector<Tetrahedron> a;
  for (const auto& t : box_tetrahedra(kBox)) clip_tetrahedron(t, n, offset, a);
  // The reference's own error (composite Gauss-Legendre across the kink of the cut) is ~1e-7.
  expect_close(integrate_tetrahedra(a, f, p, analytic()),
               halfbox_reference(kBox, n, offset, 1.0, f, p, 100), diameter_of(a),
               "analytic, half box tetrahedra", 1e-6, 1e-6);
}

}  // namespace
}  // namespace uavinspect
