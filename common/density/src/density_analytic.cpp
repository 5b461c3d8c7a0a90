// The semi-analytic integration of the density (12) over a convex cell, eqs. (9) and (11): the
// default method when nothing is excluded (density.cpp chooses). The derivation is below.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "density_parts.hpp"

namespace uavinspect::density_parts {
namespace {

// =============================================================================================
// Semi-analytic integration (the default when nothing is excluded).
//
// For one Gaussian centred at c, in coordinates x = q - c with r = |x| and f = exp(-beta r^2):
//
// Mass. G(r) = int_0^r s^2 f(s) ds tends to G_inf = sqrt(pi) / (4 beta^{3/2}), and the field
// x G(r) / r^3 is smooth with divergence f. On face F (outward unit normal n_F) x . n_F = h_F, the
// signed distance from c to the plane (offset - n_F . c, > 0 when c is on the cell's side), so
//   M_c = sum_F h_F int_F G / r^3 dA = G_inf sum_F Omega_F - sum_F T_F,
//   T_F = h_F int_F H(r) dA,  H(r) = (G_inf - G(r)) / r^3,
// where Omega_F = h_F int_F r^-3 dA is the signed solid angle of F seen from c; the solid angles
// add up to 4 pi when c is inside and to 0 when it is outside. H decays like a Gaussian, so only
// faces near c matter in T_F.
// Each face integral is a fan of signed triangles (foot point o of c on the plane, edge e):
// in polar coordinates about o, int_0^R H(sqrt(h^2 + rho^2)) rho drho
//   = G_inf [erfc(sqrt(beta) |h|) / |h| - erfc(sqrt(beta) r) / r],  r = sqrt(h^2 + R^2),
// (d/ds of -G_inf erfc(sqrt(beta) s) / s is s H(s)), and R(psi) = d_e / cos(psi) along the edge.
// With t the coordinate along the edge line from the foot of o (so d psi = d_e dt / (d_e^2 + t^2)
// and r^2 = rho_e^2 + t^2, rho_e = distance from c to the edge line):
//   T_F = G_inf [sgn(h) erfc(sqrt(beta) |h|) Theta_F
//               - h sum_e sgn(delta_e) int erfc(sqrt(beta) r) / r  d_e / (d_e^2 + t^2) dt],
// Theta_F = the angle the polygon subtends at o (2 pi inside, 0 outside), delta_e = signed
// in-plane distance from o to the edge line (> 0 on the polygon's side), d_e = |delta_e|.
// Face Gaussian. Likewise F_F = int_F f dA
//   = [exp(-beta h^2) Theta_F - sum_e sgn(delta_e) int exp(-beta r^2) d_e / (d_e^2 + t^2) dt] / 2b.
// Moments. x f = -grad f / (2 beta) gives int_P x f = -sum_F n_F F_F / (2 beta), and
// div(x f) = 3 f - 2 beta r^2 f gives int_P r^2 f = (3 M_c - sum_F h_F F_F) / (2 beta).
//
// Both edge integrands decay like exp(-beta r^2), so each edge needs quadrature only where r is
// below a cutoff, and nowhere when c is far from the edge line. The integrand depends on the
// face only through the weight d_e / (d_e^2 + t^2), so an edge's two faces share the nodes.
// Quadrature: Gauss-Legendre on pieces of the t range. A piece starts no nearer than its own
// length to the poles t = +-i d_e (pieces grow geometrically from min d_e) and spans a bounded
// change of beta t^2, larger for pieces whose integrand is small against the Gaussian's scale;
// the ratios and spans follow from the tolerance through the Gauss-Legendre error bounds.
//
// Special cases. sgn(0) = +1 and c is inside when every h_F >= 0: this is the limit from inside,
// and M_c is continuous. When c is near an edge of the cell (within kSingular sigma), the split
// of the faces through it into G_inf Omega_F - T_F is ill-conditioned (each term depends on the
// direction from the edge to c, known only to rounding); then the exact
//   M_c = sum_F R_F,  R_F = h_F int_F G / r^3 dA = G_inf Omega_F - T_F,
// is used with R_F = h_F J_F computed directly for the faces with |h_F| <= kSingular sigma:
//   J_F = G_inf sum_e sgn(delta_e) int [E(|h|) - E(r)] d_e / (d_e^2 + t^2) dt,
// E(s) = erf(sqrt(beta) s) / s (the polar integral of G / r^3 is G_inf [E(|h|) - E(r)]), whose
// integrand vanishes at the foot point and is smooth. When d_e is negligible against the
// scales of the integrand and the foot of c lies on the edge, the weight is a delta of mass pi
// and the integral is its value at t = 0 times the weight's integral.

constexpr int kGaussNodes = 10;  // Gauss-Legendre nodes per piece
// Share of IntegrationOptions::rel_tol aimed at per Gaussian (a cell's error sums those of its
// Gaussians; a Gaussian's mass over the cell may be an eighth of its full mass, at a corner).
constexpr double kAnalyticShare = 1e-2;

struct LegendreRule {
  std::array<double, kGaussNodes> x{}, w{};  // on [0, 1]
};

// Nodes and weights on [0, 1] by Newton's method on P_n, in long double.
const LegendreRule& legendre_rule() {
  static const LegendreRule rule = [] {
    LegendreRule r;
    const int n = kGaussNodes;
    for (int i = 0; i < n; ++i) {
      long double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
      long double dp = 0.0L;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1.0L, p1 = t;
        for (int k = 2; k <= n; ++k) {
          const long double p2 = ((2.0L * k - 1.0L) * t * p1 - (k - 1.0L) * p0) / k;
          p0 = p1, p1 = p2;
        }
        dp = n * (t * p1 - p0) / (t * t - 1.0L);
        const long double dt = p1 / dp;
        t -= dt;
        if (std::abs(dt) < 1e-19L) break;
      }
      r.x[i] = static_cast<double>(0.5L * (1.0L - t));
      r.w[i] = static_cast<double>(1.0L / ((1.0L - t * t) * dp * dp));
    }
    return r;
  }();
  return rule;
}

// erfcx(x) = exp(x^2) erfc(x) for x >= 0: piecewise Chebyshev interpolation (degree
// kDegree on intervals of width 1/kPerUnit) up to kEnd, sampled in long double at first use;
// beyond kEnd its asymptotic series, whose truncation error there is below 1e-17.
class ErfcxTable {
 public:
  static constexpr int kDegree = 9, kPerUnit = 8, kEnd = 16;
  ErfcxTable() {
    constexpr int n = kDegree + 1;
    coef_.resize(static_cast<std::size_t>(kEnd * kPerUnit) * n);
    for (int i = 0; i < kEnd * kPerUnit; ++i) {
      const long double a = static_cast<long double>(i) / kPerUnit, h = 1.0L / kPerUnit;
      std::array<long double, n> f{};
      for (int j = 0; j < n; ++j) {
        const long double s = std::cos(kPi * (j + 0.5L) / n);  // Chebyshev node on [-1, 1]
        const long double xx = a + 0.5L * h * (s + 1.0L);
        f[j] = std::exp(xx * xx) * std::erfc(xx);
      }
      for (int k = 0; k < n; ++k) {
        long double c = 0.0L;
        for (int j = 0; j < n; ++j) c += f[j] * std::cos(kPi * k * (j + 0.5L) / n);
        coef_[static_cast<std::size_t>(i) * n + k] =
            static_cast<double>((k == 0 ? 1.0L : 2.0L) * c / n);
      }
    }
  }
  // out[j] = erfcx(x[j]) for j < N, x[j] >= 0. The N Clenshaw recurrences run interleaved
  // (each alone is a chain of dependent multiply-adds).
  template <int N>
  void operator()(const double* x, double* out) const {
    std::array<const double*, N> c;
    std::array<double, N> s, b1, b2;
    for (int j = 0; j < N; ++j) {
      const double u = std::min(x[j], static_cast<double>(kEnd)) * kPerUnit;
      const int i = std::min(static_cast<int>(u), kEnd * kPerUnit - 1);
      s[j] = 2.0 * (u - i) - 1.0;
      c[j] = &coef_[static_cast<std::size_t>(i) * (kDegree + 1)];
      b1[j] = 0.0, b2[j] = 0.0;
    }
    for (int k = kDegree; k >= 1; --k) {
      for (int j = 0; j < N; ++j) {
        const double b0 = c[j][k] + 2.0 * s[j] * b1[j] - b2[j];
        b2[j] = b1[j], b1[j] = b0;
      }
    }
    for (int j = 0; j < N; ++j) {
      out[j] = x[j] < kEnd ? c[j][0] + s[j] * b1[j] - b2[j] : asymptotic(x[j]);
    }
  }

 private:
  // 1 / (x sqrt(pi)) sum_k (-1)^k (2k - 1)!! / (2 x^2)^k, to k = 8.
  static double asymptotic(double x) {
    const double v = 1.0 / (2.0 * x * x);
    double sum = 1.0;
    for (int k = 8; k >= 1; --k) sum = 1.0 - (2 * k - 1) * v * sum;
    return sum / (x * std::sqrt(kPi));
  }

  std::vector<double> coef_;
};

const ErfcxTable& erfcx_table() {
  static const ErfcxTable table;
  return table;
}

// The cell as the semi-analytic method needs it: unique edges with their (up to two) faces.
struct CellEdge {
  Vec3 a, b;  // start and end vertex (in the loop of face[0])
  Vec3 u;     // unit direction
  double length = 0.0;
  int faces = 0;                                           // 1 or 2
  std::array<int, 2> face{};                               // indices into CellGeometry::faces
  std::array<Vec3, 2> inward{Vec3::Zero(), Vec3::Zero()};  // per face: in-plane unit normal to
                                                           // the edge, pointing into the face
};
struct CellFace {
  Vec3 n;
  double offset = 0.0;
  std::vector<std::pair<int, int>> edges;  // (edge, side)
  std::vector<Vec3> loop;                  // vertices, counter-clockwise about n
};
struct CellGeometry {
  std::vector<CellFace> faces;
  std::vector<CellEdge> edges;
};

CellGeometry prepare_cell(const ConvexPolytope& p) {
  CellGeometry g;
  const double scale = std::max(1.0, p.diameter());
  const double min_edge = 1e-13 * scale;
  struct Open {
    int from, to, edge;
  };
  std::vector<Open> open;  // directed edges waiting for their twin
  for (const PolytopeFace& pf : p.faces) {
    // Distinct consecutive vertices; orientation checked against the plane normal.
    std::vector<int> idx;
    for (int v : pf.vertices) {
      if (idx.empty() || (p.vertices[v] - p.vertices[idx.back()]).norm() > min_edge)
        idx.push_back(v);
    }
    while (idx.size() > 1 &&
           (p.vertices[idx.front()] - p.vertices[idx.back()]).norm() <= min_edge) {
      idx.pop_back();
    }
    if (idx.size() < 3) continue;  // no area
    Vec3 area = Vec3::Zero();
    for (std::size_t i = 0; i < idx.size(); ++i) {
      area += p.vertices[idx[i]].cross(p.vertices[idx[(i + 1) % idx.size()]]);
    }
    if (area.dot(pf.plane.normal) < 0.0) std::reverse(idx.begin(), idx.end());
    CellFace face;
    face.n = pf.plane.normal;
    face.offset = pf.plane.offset;
    const int fi = static_cast<int>(g.faces.size());
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const int from = idx[i], to = idx[(i + 1) % idx.size()];
      face.loop.push_back(p.vertices[from]);
      const Vec3 d = p.vertices[to] - p.vertices[from];
      const double len = d.norm();
      const Vec3 u = d / len;
      auto twin = std::find_if(open.begin(), open.end(),
                               [&](const Open& o) { return o.from == to && o.to == from; });
      if (twin != open.end()) {
        CellEdge& e = g.edges[twin->edge];
        e.face[1] = fi;
        e.inward[1] = face.n.cross(-e.u);
        e.faces = 2;
        face.edges.emplace_back(twin->edge, 1);
        open.erase(twin);
      } else {
        CellEdge e;
        e.a = p.vertices[from];
        e.b = p.vertices[to];
        e.u = u;
        e.length = len;
        e.faces = 1;
        e.face[0] = fi;
        e.inward[0] = face.n.cross(u);
        open.push_back({from, to, static_cast<int>(g.edges.size())});
        face.edges.emplace_back(static_cast<int>(g.edges.size()), 0);
        g.edges.push_back(e);
      }
    }
    g.faces.push_back(std::move(face));
  }
  return g;
}

// Unit-weight integrals of exp(-beta |q - c|^2) over the cell: mass, first moment about c and
// second moment int |q - c|^2 f about c.
struct GaussianMoments {
  double mass = 0.0;
  Vec3 first = Vec3::Zero();
  double second = 0.0;
  double error = 0.0;     // estimated error in mass units
  std::size_t nodes = 0;  // quadrature nodes used
};

class AnalyticIntegrator {
 public:
  // tolerance: the error aimed at for each Gaussian, relative to its mass (pi / beta)^{3/2}
  // times exp(-beta r_min^2), r_min = its distance to the cell.
  AnalyticIntegrator(const CellGeometry& g, double beta, double cutoff_sigmas, double tolerance)
      : g_(g),
        beta_(beta),
        sqrt_beta_(std::sqrt(beta)),
        sigma_(1.0 / std::sqrt(2.0 * beta)),
        cutoff_(cutoff_sigmas * sigma_),
        g_inf_(std::sqrt(kPi) / (4.0 * beta * std::sqrt(beta))),
        full_mass_(std::pow(kPi / beta, 1.5)),
        singular_(kSingular * sigma_),
        tolerance_(tolerance) {
    const std::size_t nf = g.faces.size(), ne = g.edges.size();
    h_.resize(nf), theta_.resize(nf), dist2_.resize(nf), int_f_.resize(nf), int_t_.resize(nf);
    delta_.resize(ne), rho2_.resize(ne), ta_.resize(ne), tb_.resize(ne), seg2_.resize(ne);
    // Pieces and cutoffs from the tolerance (kSafety covers the constants of the error models,
    // calibrated on random polytopes against a rule with 16 nodes on pieces a third as long).
    const double eps = tolerance / kSafety;
    constexpr int n = kGaussNodes;
    // Gauss-Legendre error on exp(-lambda x) over [0, 1]: ~ lambda^{2n} (n!)^4 / ((2n + 1)
    // ((2n)!)^3). A piece spans beta dt^2 <= span0 exp(u / (2n)), u = how far (in beta r^2) its
    // integrand lies below the Gaussian's scale, so that its error is ~ eps of that scale.
    double log_c = 0.0;  // log((n!)^4 / ((2n + 1) ((2n)!)^3))
    for (int k = 1; k <= n; ++k) log_c += 4.0 * std::log(static_cast<double>(k));
    for (int k = 1; k <= 2 * n; ++k) log_c -= 3.0 * std::log(static_cast<double>(k));
    log_c -= std::log(2.0 * n + 1.0);
    span0_ = std::exp((std::log(eps) - log_c) / (2.0 * n));
    // Away from t = 0 a piece [t, g t] sees the weight's poles at +-i d_e (d_e <= t) from its
    // Bernstein ellipse of parameter rho = x + sqrt(x^2 - 1), x = (g + 1) / (g - 1); the error
    // is ~ rho^{-2n}.
    const double rho = std::exp(-std::log(eps) / (2.0 * n));
    const double x = 0.5 * (rho + 1.0 / rho);
    growth_ = std::clamp((x + 1.0) / (x - 1.0), 1.5, 8.0);
    // The first piece [0, d_min] has rho = 4.6 against the poles; halved, 8.2.
    split_near_ = std::pow(4.6, -2.0 * n) > eps;
    // Integrands below exp(-k^2 / 2) of the Gaussian's scale are dropped (k <= cutoff_sigmas):
    // over the (signed) angles of the faces' fans, at most ~ (number of faces) / 2 exp(-k^2 / 2)
    // of the Gaussian's scale.
    const double k2 = 2.0 * std::log(10.0 / tolerance);
    relative_cut_ = std::min(cutoff_, std::sqrt(k2) * sigma_);
  }

  GaussianMoments integrate(const Vec3& c);

  /// How far c lies beyond the cell's farthest face plane (0 when inside every plane): a lower
  /// bound on its distance to the cell, computed as integrate() does.
  [[nodiscard]] double outside_distance(const Vec3& c) const {
    double max_out = 0.0;
    for (const CellFace& f : g_.faces) max_out = std::max(max_out, -(f.offset - f.n.dot(c)));
    return max_out;
  }
  /// A bound on a unit Gaussian's mass over the cell from outside_distance: the mass of the
  /// half-space beyond that plane, the error integrate() reports for a Gaussian it skips.
  [[nodiscard]] double mass_bound(double max_out) const {
    return max_out > 0.0 ? 0.5 * full_mass_ * std::erfc(sqrt_beta_ * max_out) : full_mass_;
  }
  /// True when integrate() returns no integral for a Gaussian this far out (only its error).
  [[nodiscard]] bool beyond_cutoff(double max_out) const { return max_out > cutoff_; }
  [[nodiscard]] double sigma() const { return sigma_; }
  [[nodiscard]] double cutoff() const { return cutoff_; }

 private:
  static constexpr double kSafety = 100.0;
  // In-plane distance from the polygon's edge lines, in sigma, beyond which the foot point is
  // clearly inside or outside the polygon.
  static constexpr double kClear = 1e-6;
  // Distance to an edge of the cell, in sigma, below which c counts as near it: there the
  // rounding of the faces' terms, ~1e-14 m / distance of their size, would exceed ~1e-10 of the
  // mass.
  static constexpr double kSingular = 1e-4;
  // d_e against the integrand's scales below which the weight is taken as a delta (the error of
  // that is ~ d_e / scale of the edge's integral).
  static constexpr double kDelta = 1e-12;

  struct Side {
    int face;
    double d, sign, h;
    double sum_f = 0.0, sum_t = 0.0;
  };
  /// Where c lies against the face planes: inside all, and the extremes of the offsets h_F.
  struct Planes {
    bool inside = true;
    double max_out = 0.0;                                    // max -h_F, >= 0
    double min_h = std::numeric_limits<double>::infinity();  // min h_F
  };
  // The steps of integrate(), in their order; each reads what the earlier ones left.
  Planes face_offsets(const Vec3& c);
  bool edge_geometry(const Vec3& c);
  double face_angles();
  [[nodiscard]] double edge_angles(std::size_t f) const;
  void edge_integrals(std::size_t e, double r_min2, double rcut2);
  void range_integrals(double lo, double hi, double rho2, double r_min2,
                       const std::array<Side, 2>& sides, int count);
  GaussianMoments moments(const Vec3& c, bool inside, bool singular, double r_min2, double rcut2);
  void quadrature(double lo, double hi, double rho2, double r_min2, std::array<Side, 2>& sides,
                  int count);
  double near_face(std::size_t f);
  double near_quadrature(double lo, double hi, double rho2, double habs, double d);
  double solid_angle(const CellFace& f, const Vec3& c) const;

  const CellGeometry& g_;
  double beta_, sqrt_beta_, sigma_, cutoff_, g_inf_, full_mass_, singular_, tolerance_;
  double span0_ = 0.0, growth_ = 2.0, relative_cut_ = 0.0;
  bool split_near_ = true;
  std::vector<double> h_, theta_, dist2_, int_f_, int_t_;
  std::vector<std::array<double, 2>> delta_;
  std::vector<double> rho2_, ta_, tb_, seg2_;
  std::size_t nodes_ = 0;
};

// Adds int over |t| in [lo, hi] of {exp(-beta r^2), erfc(sqrt(beta) r) / r} d / (d^2 + t^2) dt,
// r^2 = rho2 + t^2, to each side's sums (lo >= 0).
void AnalyticIntegrator::quadrature(double lo, double hi, double rho2, double r_min2,
                                    std::array<Side, 2>& sides, int count) {
  using Nodes = Eigen::Array<double, kGaussNodes, 1>;
  const LegendreRule& rule = legendre_rule();
  const Nodes x = Eigen::Map<const Nodes>(rule.x.data());
  const Nodes w = Eigen::Map<const Nodes>(rule.w.data());
  const ErfcxTable& erfcx = erfcx_table();
  double d_min = std::numeric_limits<double>::infinity();
  bool need_t = false;
  for (int k = 0; k < count; ++k) {
    d_min = std::min(d_min, sides[k].d);
    need_t = need_t || sides[k].h != 0.0;
  }
  double tau = lo;
  while (tau < hi) {
    // Pieces near t = 0: [0, d_min] or [0, d_min / 2], [d_min / 2, d_min]; beyond, each is at
    // most growth_ times longer.
    double next = tau < d_min ? d_min : growth_ * tau;
    if (split_near_ && tau < 0.5 * d_min) next = 0.5 * d_min;
    const double excess = std::max(0.0, beta_ * (rho2 + tau * tau - r_min2));
    const double span = span0_ * std::exp(excess / (2.0 * kGaussNodes));
    next = std::min({next, std::sqrt(tau * tau + span / beta_), hi});
    const double len = next - tau;
    const Nodes t = tau + len * x;
    const Nodes t2 = t.square();
    const Nodes r2 = rho2 + t2;
    const Nodes e = (-beta_ * r2).exp();  // exp(-beta r^2)
    Nodes q = Nodes::Zero();              // erfc(sqrt(beta) r) / r = exp(-beta r^2) erfcx / r
    if (need_t) {
      const Nodes r = r2.sqrt();
      const Nodes xr = sqrt_beta_ * r;
      erfcx.operator()<kGaussNodes>(xr.data(), q.data());
      q *= e / r;
    }
    for (int k = 0; k < count; ++k) {
      const double d = sides[k].d;
      const Nodes c = (len * d) * w / (d * d + t2);
      sides[k].sum_f += (c * e).sum();
      sides[k].sum_t += (c * q).sum();
    }
    nodes_ += kGaussNodes;
    tau = next;
  }
}

// J_F of face f (see the top of this section), over the whole face: E(r) decays only like 1/r.
double AnalyticIntegrator::near_face(std::size_t f) {
  const double habs = std::abs(h_[f]);
  double sum = 0.0;
  for (const auto& [e, side] : g_.faces[f].edges) {
    const double dl = delta_[e][side];
    if (dl == 0.0) continue;
    const double d = std::abs(dl), ta = ta_[e], tb = tb_[e], rho2 = rho2_[e];
    double part = 0.0;
    if (ta < 0.0 && tb > 0.0) {
      part = near_quadrature(0.0, -ta, rho2, habs, d) + near_quadrature(0.0, tb, rho2, habs, d);
    } else {
      part = near_quadrature(std::min(std::abs(ta), std::abs(tb)),
                             std::max(std::abs(ta), std::abs(tb)), rho2, habs, d);
    }
    sum += dl > 0.0 ? part : -part;
  }
  return g_inf_ * sum;
}

// int over [lo, hi] of [E(|h|) - E(sqrt(rho2 + t^2))] d / (d^2 + t^2) dt, lo >= 0.
double AnalyticIntegrator::near_quadrature(double lo, double hi, double rho2, double habs,
                                           double d) {
  auto e_of = [&](double r) {
    const double x = sqrt_beta_ * r;
    return x > 1e-8 ? std::erf(x) / r : sqrt_beta_ * 2.0 / std::sqrt(kPi) * (1.0 - x * x / 3.0);
  };
  const double eh = e_of(habs);
  const double rho = std::sqrt(rho2);
  if (!(hi > lo)) return 0.0;
  if (lo == 0.0 && d < kDelta * std::min(rho, sigma_)) return (eh - e_of(rho)) * std::atan2(hi, d);
  const LegendreRule& rule = legendre_rule();
  double sum = 0.0, tau = lo;
  while (tau < hi) {
    double next = tau < d ? d : growth_ * tau;
    if (split_near_ && tau < 0.5 * d) next = 0.5 * d;
    next = std::min(next, hi);
    const double len = next - tau;
    for (int j = 0; j < kGaussNodes; ++j) {
      const double t = tau + len * rule.x[j];
      sum += len * rule.w[j] * d / (d * d + t * t) * (eh - e_of(std::sqrt(rho2 + t * t)));
    }
    nodes_ += kGaussNodes;
    tau = next;
  }
  return sum;
}

// Signed solid angle of face f seen from c (> 0 when c is on the inner side): fan of triangles,
// each by tan(Omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|).
double AnalyticIntegrator::solid_angle(const CellFace& f, const Vec3& c) const {
  double omega = 0.0;
  const Vec3 a = f.loop[0] - c;
  const double la = a.norm();
  for (std::size_t i = 1; i + 1 < f.loop.size(); ++i) {
    const Vec3 b = f.loop[i] - c, d = f.loop[i + 1] - c;
    const double lb = b.norm(), ld = d.norm();
    const double num = a.dot(b.cross(d));
    const double den = la * lb * ld + a.dot(b) * ld + a.dot(d) * lb + b.dot(d) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega;
}

GaussianMoments AnalyticIntegrator::integrate(const Vec3& c) {
  GaussianMoments out;
  nodes_ = 0;
  const Planes planes = face_offsets(c);
  // Outside some face plane by more than the cutoff: negligible. Its mass is at most that of the
  // half-space beyond that plane.
  if (planes.max_out > cutoff_) {
    out.error = 0.5 * full_mass_ * std::erfc(sqrt_beta_ * planes.max_out);
    return out;
  }
  // Deeper than the cutoff inside every face plane: the whole Gaussian. The error is the mass
  // beyond the ball of radius min_h (chi distribution with 3 degrees of freedom).
  if (planes.min_h >= relative_cut_) {
    out.mass = full_mass_;
    out.second = 1.5 / beta_ * full_mass_;
    const double k = planes.min_h / sigma_;
    out.error = full_mass_ *
                (std::erfc(k / std::sqrt(2.0)) + std::sqrt(2.0 / kPi) * k * std::exp(-0.5 * k * k));
    return out;
  }
  const bool singular = edge_geometry(c);
  double r_min2 = face_angles();
  if (planes.inside || singular) r_min2 = 0.0;
  if (r_min2 > cutoff_ * cutoff_) {
    out.error = 0.5 * full_mass_ * std::erfc(sqrt_beta_ * std::sqrt(r_min2));
    return out;
  }
  // Integrands below exp(-beta r_cut^2) = exp(-beta r_min^2) exp(-cutoff^2 / (2 sigma^2)) are
  // dropped: the cutoff is relative to the Gaussian's own scale over the cell.
  const double rcut2 = r_min2 + relative_cut_ * relative_cut_;
  std::fill(int_f_.begin(), int_f_.end(), 0.0);
  std::fill(int_t_.begin(), int_t_.end(), 0.0);
  for (std::size_t e = 0; e < g_.edges.size(); ++e) edge_integrals(e, r_min2, rcut2);
  return moments(c, planes.inside, singular, r_min2, rcut2);
}

AnalyticIntegrator::Planes AnalyticIntegrator::face_offsets(const Vec3& c) {
  Planes planes;
  for (std::size_t f = 0; f < g_.faces.size(); ++f) {
    h_[f] = g_.faces[f].offset - g_.faces[f].n.dot(c);
    planes.inside = planes.inside && h_[f] >= 0.0;
    planes.max_out = std::max(planes.max_out, -h_[f]);
    planes.min_h = std::min(planes.min_h, h_[f]);
  }
  return planes;
}

bool AnalyticIntegrator::edge_geometry(const Vec3& c) {
  // Edge geometry: foot of c on the edge line at t = 0, the edge spans [ta, tb] (each end from
  // its own vertex, so that an end near the foot keeps its relative precision).
  bool singular = false;
  for (std::size_t e = 0; e < g_.edges.size(); ++e) {
    const CellEdge& edge = g_.edges[e];
    const Vec3 ca = c - edge.a;
    const double s = ca.dot(edge.u);
    ta_[e] = -s;
    tb_[e] = (edge.b - c).dot(edge.u);
    rho2_[e] = (ca - s * edge.u).squaredNorm();
    const double along = ta_[e] > 0.0 ? ta_[e] : (tb_[e] < 0.0 ? tb_[e] : 0.0);
    seg2_[e] = rho2_[e] + along * along;
    singular = singular || seg2_[e] <= singular_ * singular_;
    for (int k = 0; k < edge.faces; ++k) delta_[e][k] = ca.dot(edge.inward[k]);
  }
  return singular;
}

double AnalyticIntegrator::face_angles() {
  // Per face: the angle Theta_F the polygon subtends at the foot point, and the squared distance
  // from c. Theta_F is 2 pi or 0 when the foot point is clearly inside or outside; near the
  // polygon's boundary it is the sum of the edges' signed angles, from the same numbers as the
  // weights' integrals, so that rounding in the edges' geometry cancels between the two.
  double r_min2 = std::numeric_limits<double>::infinity();
  const double clear = kClear * sigma_;
  for (std::size_t f = 0; f < g_.faces.size(); ++f) {
    bool all_inside = true, any_outside = false, outside = false;
    double d2 = std::numeric_limits<double>::infinity();
    for (const auto& [e, side] : g_.faces[f].edges) {
      const double dl = delta_[e][side];
      outside = outside || dl < 0.0;
      any_outside = any_outside || dl < -clear;
      all_inside = all_inside && dl > clear;
      d2 = std::min(d2, seg2_[e]);
    }
    if (all_inside) {
      theta_[f] = 2.0 * kPi;
    } else if (any_outside) {
      theta_[f] = 0.0;
    } else {
      theta_[f] = edge_angles(f);
    }
    dist2_[f] = outside ? d2 : h_[f] * h_[f];
    r_min2 = std::min(r_min2, dist2_[f]);
  }
  return r_min2;
}

double AnalyticIntegrator::edge_angles(std::size_t f) const {
  double sum = 0.0;
  for (const auto& [e, side] : g_.faces[f].edges) {
    const double dl = delta_[e][side], d = std::abs(dl);
    if (dl == 0.0) continue;
    const double ta = ta_[e], tb = tb_[e];
    const double angle = ta < 0.0 && tb > 0.0
                             ? std::atan2(-ta, d) + std::atan2(tb, d)
                             : std::abs(std::atan2(std::abs(tb), d) - std::atan2(std::abs(ta), d));
    sum += dl > 0.0 ? angle : -angle;
  }
  return sum;
}

void AnalyticIntegrator::edge_integrals(std::size_t e, double r_min2, double rcut2) {
  const double rho2 = rho2_[e];
  if (rho2 >= rcut2) return;
  const CellEdge& edge = g_.edges[e];
  std::array<Side, 2> sides;
  int count = 0;
  for (int k = 0; k < edge.faces; ++k) {
    const int f = edge.face[k];
    const double dl = delta_[e][k];
    if (dl == 0.0 || h_[f] * h_[f] >= rcut2) continue;
    sides[count++] = Side{f, std::abs(dl), dl > 0.0 ? 1.0 : -1.0, h_[f]};
  }
  if (count == 0) return;
  const double tcut = std::sqrt(rcut2 - rho2);
  const double ta = ta_[e], tb = tb_[e];
  // The ranges of |t|: two halves when the foot of c lies on the edge.
  std::array<std::pair<double, double>, 2> ranges;
  int nranges = 0;
  if (ta < 0.0 && tb > 0.0) {
    ranges[nranges++] = {0.0, std::min(-ta, tcut)};
    ranges[nranges++] = {0.0, std::min(tb, tcut)};
  } else {
    const double lo = std::min(std::abs(ta), std::abs(tb));
    const double hi = std::max(std::abs(ta), std::abs(tb));
    if (lo < tcut) ranges[nranges++] = {lo, std::min(hi, tcut)};
  }
  for (int i = 0; i < nranges; ++i) {
    const auto [lo, hi] = ranges[i];
    if (!(hi > lo)) continue;
    range_integrals(lo, hi, rho2, r_min2, sides, count);
  }
}

void AnalyticIntegrator::range_integrals(double lo, double hi, double rho2, double r_min2,
                                         const std::array<Side, 2>& sides, int count) {
  const double rho = std::sqrt(rho2);
  const double scale = std::min(rho, sigma_);
  // Weights narrower than the integrand's scales, at the foot of c: a delta at t = 0.
  std::array<Side, 2> quad;
  int nquad = 0;
  for (int k = 0; k < count; ++k) {
    Side s = sides[k];
    if (lo == 0.0 && s.d < kDelta * scale) {
      const double mass = std::atan2(hi, s.d);
      int_f_[s.face] += s.sign * mass * std::exp(-beta_ * rho2);
      int_t_[s.face] += s.sign * mass * (rho > 0.0 ? std::erfc(sqrt_beta_ * rho) / rho : 0.0);
    } else {
      quad[nquad++] = s;
    }
  }
  if (nquad == 0) return;
  quadrature(lo, hi, rho2, r_min2, quad, nquad);
  for (int k = 0; k < nquad; ++k) {
    int_f_[quad[k].face] += quad[k].sign * quad[k].sum_f;
    int_t_[quad[k].face] += quad[k].sign * quad[k].sum_t;
  }
}

GaussianMoments AnalyticIntegrator::moments(const Vec3& c, bool inside, bool singular,
                                            double r_min2, double rcut2) {
  GaussianMoments out;
  double mass = 0.0;
  if (!singular) mass = inside ? 4.0 * kPi * g_inf_ : 0.0;
  Vec3 surface = Vec3::Zero();  // sum_F n_F F_F
  double offset_sum = 0.0;      // sum_F h_F F_F
  for (std::size_t f = 0; f < g_.faces.size(); ++f) {
    const double h = h_[f];
    const bool near_plane = std::abs(h) <= singular_;
    if (singular) mass += near_plane ? h * near_face(f) : g_inf_ * solid_angle(g_.faces[f], c);
    if (h * h >= rcut2) continue;
    const double sgn = h >= 0.0 ? 1.0 : -1.0;
    const double t_face =
        g_inf_ * (sgn * std::erfc(sqrt_beta_ * std::abs(h)) * theta_[f] - h * int_t_[f]);
    if (!(singular && near_plane)) mass -= t_face;
    const double f_face = (std::exp(-beta_ * h * h) * theta_[f] - int_f_[f]) / (2.0 * beta_);
    surface += g_.faces[f].n * f_face;
    offset_sum += h * f_face;
  }
  out.mass = mass;
  out.first = -surface / (2.0 * beta_);
  out.second = (3.0 * mass - offset_sum) / (2.0 * beta_);
  // The quadrature and the relative cut aim at tolerance_ of the Gaussian's scale.
  out.error = tolerance_ * full_mass_ * std::exp(-beta_ * r_min2);
  out.nodes = nodes_;
  return out;
}

}  // namespace

// Gaussians much wider than the cell: the analytic terms (~ sigma^3 each) cancel down to the
// cell's mass (~ D^3); rounding then costs ~1e-13 (sigma / D)^3.5 relatively on the mass and first
// moment (measured: 4e-12 at sigma / D = 4, 1e-9 at 16, 1e-6 at 100), and another (sigma / D)^2
// on the second moment, whose formula divides by 2 beta (measured: 3e-8 at 10, 4e-5 at 30). The
// cubature is used where ~3e-13 (sigma / D)^5.5 exceeds the analytic share of rel_tol (and
// sigma > D): the density is nearly polynomial over the cell there and the cubature is cheap.
bool wide_gaussians(double beta, double diameter, double rel_tol) {
  const double sigma = 1.0 / std::sqrt(2.0 * beta);
  const double limit = std::max(1.0, std::pow(kAnalyticShare * rel_tol / 3e-13, 1.0 / 5.5));
  return sigma > limit * diameter;
}

// A tetrahedron as a polytope: faces counter-clockwise seen from outside, outward planes.
ConvexPolytope tetrahedron_polytope(Tetrahedron t) {
  if ((t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0])) < 0.0) std::swap(t[1], t[2]);
  ConvexPolytope p;
  p.vertices.assign(t.begin(), t.end());
  for (const std::array<int, 3>& loop :
       {std::array<int, 3>{0, 2, 1}, std::array<int, 3>{0, 1, 3}, std::array<int, 3>{0, 3, 2},
        std::array<int, 3>{1, 2, 3}}) {
    PolytopeFace f;
    f.vertices.assign(loop.begin(), loop.end());
    const Vec3 n = (t[loop[1]] - t[loop[0]]).cross(t[loop[2]] - t[loop[0]]).normalized();
    f.plane = HalfSpace{n, n.dot(t[loop[0]])};
    f.source = kSliverFace;
    p.faces.push_back(std::move(f));
  }
  return p;
}

namespace {

// The Gaussians' integrals over the cell, per Gaussian. `skipped` marks those not integrated,
// whose `moments[l].error` is then their bound on the cell (unit weight).
struct PerGaussian {
  std::vector<GaussianMoments> moments;
  std::vector<char> skipped;
};

// Every Gaussian of nonzero weight integrated, in their order (tail_tol = 0).
PerGaussian integrate_all(AnalyticIntegrator& integ, const GaussianField& field) {
  const std::size_t n = field.centers.size();
  PerGaussian out{std::vector<GaussianMoments>(n), std::vector<char>(n, 0)};
  for (std::size_t l = 0; l < n; ++l) {
    if (field.weights[l] != 0.0) out.moments[l] = integ.integrate(field.centers[l]);
  }
  return out;
}

// The tail cut of IntegrationOptions::tail_tol: Gaussians in bins of outside_distance (sigma / 2
// wide, nearest first) are integrated until the mass bounds of those left add up to at most
// tail_tol times |the mass integrated so far|; the rest are skipped with their bound as error.
PerGaussian integrate_nearest(AnalyticIntegrator& integ, const GaussianField& field,
                              double tail_tol) {
  const std::size_t n = field.centers.size();
  PerGaussian out{std::vector<GaussianMoments>(n), std::vector<char>(n, 0)};
  const double width = 0.5 * integ.sigma();
  const int bins = static_cast<int>(std::ceil(integ.cutoff() / width)) + 1;
  std::vector<int> bin(n, -1), start(static_cast<std::size_t>(bins) + 1, 0);
  std::vector<double> tail(static_cast<std::size_t>(bins) + 1, 0.0);  // bounds of bins >= b
  for (std::size_t l = 0; l < n; ++l) {
    const double w = field.weights[l];
    if (w == 0.0) continue;
    const double max_out = integ.outside_distance(field.centers[l]);
    out.moments[l].error = integ.mass_bound(max_out);
    if (integ.beyond_cutoff(max_out)) {
      out.skipped[l] = 1;
      continue;
    }
    bin[l] = std::min(bins - 1, static_cast<int>(max_out / width));
    tail[bin[l]] += std::abs(w) * out.moments[l].error;
    ++start[bin[l] + 1];
  }
  for (int b = bins - 1; b >= 0; --b) tail[b] += tail[b + 1];
  for (int b = 0; b < bins; ++b) start[b + 1] += start[b];
  std::vector<int> order(static_cast<std::size_t>(start[bins]));
  std::vector<int> next(start.begin(), start.end() - 1);
  for (std::size_t l = 0; l < n; ++l) {
    if (bin[l] >= 0) order[next[bin[l]]++] = static_cast<int>(l);
  }
  double mass = 0.0;
  int b = 0;
  for (; b < bins && tail[b] > tail_tol * std::abs(mass); ++b) {
    for (int k = start[b]; k < start[b + 1]; ++k) {
      const auto l = static_cast<std::size_t>(order[k]);
      out.moments[l] = integ.integrate(field.centers[l]);
      mass += field.weights[l] * out.moments[l].mass;
    }
  }
  for (int k = start[b]; k < start[bins]; ++k) out.skipped[order[k]] = 1;
  return out;
}

}  // namespace

// Integrals of the field over the cell by the semi-analytic method.
CellIntegrals analytic_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                            const IntegrationOptions& options) {
  CellIntegrals result;
  if (cell.empty() || field.alpha == 0.0) return result;
  const CellGeometry geometry = prepare_cell(cell);
  if (geometry.faces.empty()) return result;
  // The errors scale with a Gaussian's mass (its terms cancel down to its mass over the cell),
  // which the cell's volume bounds: small cells get a tighter tolerance.
  const double full_mass = std::pow(kPi / field.beta, 1.5);
  const double tolerance = std::clamp(kAnalyticShare * options.rel_tol, 1e-14, 1e-3) *
                           std::min(1.0, cell.volume() / full_mass);
  AnalyticIntegrator integ(geometry, field.beta, options.cutoff_sigmas, std::max(tolerance, 1e-15));
  const PerGaussian per = options.tail_tol > 0.0 ? integrate_nearest(integ, field, options.tail_tol)
                                                 : integrate_all(integ, field);
  // Summed in the Gaussians' order, whichever order they were integrated in.
  double mass = 0.0, cost = 0.0, error = 0.0;
  Vec3 first = Vec3::Zero();
  for (std::size_t l = 0; l < field.centers.size(); ++l) {
    const double w = field.weights[l];
    if (w == 0.0) continue;
    const Vec3& c = field.centers[l];
    const GaussianMoments& m = per.moments[l];
    result.points += m.nodes;
    if (per.skipped[l] || (m.mass == 0.0 && m.second == 0.0)) {
      error += std::abs(w) * m.error;
      continue;
    }
    const Vec3 cp = c - p;
    mass += w * m.mass;
    first += w * (c * m.mass + m.first);
    cost += w * 0.5 * (m.second + 2.0 * cp.dot(m.first) + cp.squaredNorm() * m.mass);
    error += std::abs(w) * m.error;
  }
  const double a = field.alpha;
  result.mass = a * mass;  // eq. (11)
  result.first_moment = a * first;
  result.cost = a * cost;  // the cell's term of eq. (9)
  result.error_estimate = std::abs(a) * error;
  result.kernel_evaluations = result.points;
  return result;
}

}  // namespace uavinspect::density_parts
