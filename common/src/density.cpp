// The Gaussian density of eq. (12) and its integrals over a Voronoi cell, eqs. (9) and (11).
//
// Globally adaptive cubature over tetrahedra. A "region" is a tetrahedron T whose value is the
// degree-5 rule applied to its 8 midpoint-subdivision children, and whose error is the difference
// between that and the rule applied to T itself. Regions are kept in a max-heap on the error;
// the worst is split into its 8 children (whose rule values are already known) until the summed
// error meets the tolerance. Gaussians are culled once against the cell's bounding sphere (fixed
// cutoff), then in every region against a share of the tolerance; the survivors are handed down
// to its children.
#include "uavinspect/density.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace uavinspect {
namespace {

// The moments integrated per tetrahedron: mass, first moment about the cell centre c, cost.
using Moments = Eigen::Matrix<double, 5, 1>;

constexpr int kChildren = 8;
constexpr double kPi = std::numbers::pi;

[[noreturn]] void bad_input(const std::string& key, double value, const std::string& expected) {
  std::ostringstream s;
  s << "density integration: " << key << " = " << value << ": expected " << expected;
  throw InputError(s.str());
}

void validate(const GaussianField& field, const IntegrationOptions& o) {
  if (field.weights.size() != field.centers.size()) {
    std::ostringstream s;
    s << "GaussianField: weights has " << field.weights.size() << " entries, centers has "
      << field.centers.size() << ": expected the same number";
    throw InputError(s.str());
  }
  if (!(field.beta > 0.0) || !std::isfinite(field.beta)) {
    bad_input("GaussianField.beta", field.beta, "a finite value > 0 [1/m^2]");
  }
  if (!std::isfinite(field.alpha)) bad_input("GaussianField.alpha", field.alpha, "a finite value");
  if (!(o.rel_tol >= 0.0)) bad_input("IntegrationOptions.rel_tol", o.rel_tol, ">= 0");
  if (!(o.abs_tol >= 0.0)) bad_input("IntegrationOptions.abs_tol", o.abs_tol, ">= 0");
  if (o.max_depth < 1 || o.max_depth > 12) {
    bad_input("IntegrationOptions.max_depth", o.max_depth, "an integer in [1, 12]");
  }
  if (!(o.cutoff_sigmas > 0.0)) {
    bad_input("IntegrationOptions.cutoff_sigmas", o.cutoff_sigmas, "> 0");
  }
}

double tet_volume(const Tetrahedron& t) {
  return std::abs((t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0]))) / 6.0;
}

// Bounding sphere of a tetrahedron: centred at its centroid (not minimal, but within a factor
// 3/2 of it and cheap).
struct Sphere {
  Vec3 center;
  double radius;
};
Sphere tet_sphere(const Tetrahedron& t) {
  const Vec3 c = 0.25 * (t[0] + t[1] + t[2] + t[3]);
  double r2 = 0.0;
  for (const Vec3& v : t) r2 = std::max(r2, (v - c).squaredNorm());
  return {c, std::sqrt(r2)};
}

// The 8 children of the midpoint subdivision: 4 corner tetrahedra and the inner octahedron cut
// along its shortest diagonal (keeps the children's shape bounded through repeated subdivision).
std::array<Tetrahedron, kChildren> subdivide(const Tetrahedron& t) {
  const Vec3 m01 = 0.5 * (t[0] + t[1]), m02 = 0.5 * (t[0] + t[2]), m03 = 0.5 * (t[0] + t[3]);
  const Vec3 m12 = 0.5 * (t[1] + t[2]), m13 = 0.5 * (t[1] + t[3]), m23 = 0.5 * (t[2] + t[3]);
  std::array<Tetrahedron, kChildren> c;
  c[0] = {t[0], m01, m02, m03};
  c[1] = {m01, t[1], m12, m13};
  c[2] = {m02, m12, t[2], m23};
  c[3] = {m03, m13, m23, t[3]};
  // Octahedron: opposite pairs (m01,m23), (m02,m13), (m03,m12). Around a diagonal (a, opp a) the
  // other four form the cycle (x, y, opp x, opp y).
  const double d0 = (m01 - m23).squaredNorm();
  const double d1 = (m02 - m13).squaredNorm();
  const double d2 = (m03 - m12).squaredNorm();
  Vec3 a, b;
  std::array<Vec3, 4> ring;
  if (d0 <= d1 && d0 <= d2) {
    a = m01, b = m23, ring = {m02, m03, m13, m12};
  } else if (d1 <= d2) {
    a = m02, b = m13, ring = {m01, m03, m23, m12};
  } else {
    a = m03, b = m12, ring = {m01, m02, m23, m13};
  }
  for (int i = 0; i < 4; ++i) c[4 + i] = {a, b, ring[i], ring[(i + 1) % 4]};
  return c;
}

// Gaussians with nonzero weight that survived the cell-level cull, as flat arrays.
struct Kernels {
  std::vector<double> x, y, z, w;
};

class Integrator {
 public:
  Integrator(const Kernels& k, double beta, const Vec3& center, const Vec3& p,
             const IntegrationOptions& o)
      : k_(k), beta_(beta), sigma_(1.0 / std::sqrt(2.0 * beta)), c_(center), p_(p), o_(o) {
    const auto& rule = tetrahedron_rule();
    nodes_ = static_cast<int>(rule.weights.size());
  }

  struct Culled {
    std::vector<int> kept;
    double dropped = 0.0;      // sum of the dropped Gaussians' density bounds
    double near_weight = 0.0;  // sum of |w| of the kept Gaussians centred within r + sigma
  };
  // The Gaussians of `from` that matter over the sphere s. Gaussian l is dropped when its bound
  // on the density anywhere in the sphere, |w_l| exp(-beta (d_l - r)_+^2), is at most
  // budget / |from|, so the dropped bounds sum to at most `budget`.
  Culled cull(const std::vector<int>& from, const Sphere& s, double budget) const {
    Culled c;
    c.kept.reserve(from.size());
    const double share = from.empty() ? 0.0 : budget / static_cast<double>(from.size());
    for (int l : from) {
      const double dx = k_.x[l] - s.center.x(), dy = k_.y[l] - s.center.y();
      const double dz = k_.z[l] - s.center.z();
      const double gap = std::max(0.0, std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius);
      const double w = std::abs(k_.w[l]);
      const double bound = w * std::exp(-beta_ * gap * gap);
      if (bound <= share) {
        c.dropped += bound;
      } else {
        c.kept.push_back(l);
        if (gap <= sigma_) c.near_weight += w;
      }
    }
    return c;
  }

  // The degree-5 rule on each of n tetrahedra, all with Gaussians `g` (a superset of what each
  // needs). One batch: the points of all n tetrahedra are evaluated together.
  void evaluate(const Tetrahedron* tets, int n, const std::vector<int>& g, Moments* out) {
    for (int i = 0; i < n; ++i) out[i].setZero();
    if (g.empty()) return;
    const auto& rule = tetrahedron_rule();
    const int np = n * nodes_;
    px_.resize(np), py_.resize(np), pz_.resize(np), phi_.setZero(np);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < nodes_; ++j) {
        const auto& lam = rule.nodes[j];
        const Vec3 x = lam[0] * tets[i][0] + lam[1] * tets[i][1] + lam[2] * tets[i][2] +
                       lam[3] * tets[i][3];
        px_[i * nodes_ + j] = x.x(), py_[i * nodes_ + j] = x.y(), pz_[i * nodes_ + j] = x.z();
      }
    }
    points_ += static_cast<std::size_t>(np);
    bool all_excluded = false;
    if (o_.exclude != nullptr) {
      batch_.resize(np);
      for (int k = 0; k < np; ++k) batch_[k] = Vec3(px_[k], py_[k], pz_[k]);
      excluded_.assign(np, 0);
      (*o_.exclude)(batch_, excluded_);
      excluded_.resize(np, 0);  // tolerate a callee that resizes `out`
      all_excluded = std::all_of(excluded_.begin(), excluded_.begin() + np,
                                 [](char e) { return e != 0; });
    }
    if (!all_excluded) {
      // The hot loop: one vectorised exp over the batch per Gaussian.
      const double nb = -beta_;
      for (int l : g) {
        const double qx = k_.x[l], qy = k_.y[l], qz = k_.z[l];
        phi_ += k_.w[l] *
                (nb * ((px_ - qx).square() + (py_ - qy).square() + (pz_ - qz).square())).exp();
      }
      kernel_evaluations_ += static_cast<std::size_t>(np) * g.size();
      if (o_.exclude != nullptr) {
        for (int k = 0; k < np; ++k) {
          if (excluded_[k]) phi_[k] = 0.0;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      const double vol = tet_volume(tets[i]);
      Moments m = Moments::Zero();
      for (int j = 0; j < nodes_; ++j) {
        const int k = i * nodes_ + j;
        const Vec3 x(px_[k], py_[k], pz_[k]);
        const double f = rule.weights[j] * phi_[k];
        m[0] += f;
        m.segment<3>(1) += f * (x - c_);
        m[4] += f * 0.5 * (x - p_).squaredNorm();
      }
      out[i] = vol * m;
    }
  }

  std::size_t points() const { return points_; }
  std::size_t kernel_evaluations() const { return kernel_evaluations_; }

 private:
  const Kernels& k_;
  double beta_, sigma_;
  Vec3 c_, p_;
  const IntegrationOptions& o_;
  int nodes_ = 0;
  Eigen::ArrayXd px_, py_, pz_, phi_;
  std::vector<Vec3> batch_;
  std::vector<char> excluded_;
  std::size_t points_ = 0, kernel_evaluations_ = 0;
};

struct Region {
  Tetrahedron tet;
  int depth = 0;
  Moments value = Moments::Zero();  // sum of the children's rule values
  std::array<Moments, kChildren> child_values;
  double error = 0.0;
  std::vector<int> gaussians;  // kept only while the region may still be split
  double dropped = 0.0;        // density bound of the Gaussians culled on the way down to here
  bool live = true;
};

}  // namespace

double GaussianField::operator()(const Vec3& q) const {
  if (weights.size() != centers.size()) {
    std::ostringstream s;
    s << "GaussianField: weights has " << weights.size() << " entries, centers has "
      << centers.size() << ": expected the same number";
    throw InputError(s.str());
  }
  double sum = 0.0;
  for (std::size_t l = 0; l < centers.size(); ++l) {
    if (weights[l] != 0.0) sum += weights[l] * std::exp(-beta * (q - centers[l]).squaredNorm());
  }
  return alpha * sum;  // eq. (12)
}

const TetrahedronRule& tetrahedron_rule() {
  // Solved from the 6 moment equations of the S4-invariant polynomials of degree <= 5 (1, p2, p3,
  // p4, p2^2, p5 in barycentric power sums) by Newton's method; verified in test_density.
  static const TetrahedronRule rule = [] {
    TetrahedronRule r;
    r.degree = 5;
    const double w1 = 0.07349304311636169, a1 = 0.09273525031089111;
    const double w2 = 0.11268792571801488, a2 = 0.3108859192633006;
    const double w3 = 0.04254602077708229, b = 0.045503704125650794;
    for (const auto& [w, a] : {std::pair{w1, a1}, std::pair{w2, a2}}) {
      const double c = 1.0 - 3.0 * a;
      for (int i = 0; i < 4; ++i) {
        std::array<double, 4> lam = {a, a, a, a};
        lam[i] = c;
        r.nodes.push_back(lam);
        r.weights.push_back(w);
      }
    }
    const double c = 0.5 - b;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        std::array<double, 4> lam = {c, c, c, c};
        lam[i] = b, lam[j] = b;
        r.nodes.push_back(lam);
        r.weights.push_back(w3);
      }
    }
    return r;
  }();
  return rule;
}

CellIntegrals integrate_tetrahedra(const std::vector<Tetrahedron>& tetrahedra,
                                   const GaussianField& field, const Vec3& p,
                                   const IntegrationOptions& options) {
  validate(field, options);
  CellIntegrals result;

  std::vector<Tetrahedron> tets;
  std::vector<double> volumes;
  for (const Tetrahedron& t : tetrahedra) {
    const double v = tet_volume(t);
    if (v > 0.0) tets.push_back(t), volumes.push_back(v);
  }
  if (tets.empty()) return result;

  // Cell centre (volume-weighted centroid) and bounding sphere about it.
  double volume = 0.0;
  Vec3 center = Vec3::Zero();
  for (std::size_t i = 0; i < tets.size(); ++i) {
    volume += volumes[i];
    center += volumes[i] * 0.25 * (tets[i][0] + tets[i][1] + tets[i][2] + tets[i][3]);
  }
  center /= volume;
  double radius2 = 0.0, reach_p2 = 0.0;
  for (const Tetrahedron& t : tets) {
    for (const Vec3& v : t) {
      radius2 = std::max(radius2, (v - center).squaredNorm());
      reach_p2 = std::max(reach_p2, (v - p).squaredNorm());
    }
  }
  const double radius = std::sqrt(radius2);
  // Normalisers that put the first moment and the cost in mass units for the error measure.
  const double inv_radius = radius > 0.0 ? 1.0 / radius : 0.0;
  const double inv_cost_scale = reach_p2 > 0.0 ? 2.0 / reach_p2 : 0.0;

  // Cell-level cull; zero weights (inspected targets) are dropped here.
  const double sigma = 1.0 / std::sqrt(2.0 * field.beta);
  const double cutoff = options.cutoff_sigmas * sigma;
  Kernels k;
  {
    const double reach = radius + cutoff;
    for (std::size_t l = 0; l < field.centers.size(); ++l) {
      if (field.weights[l] == 0.0) continue;
      if ((field.centers[l] - center).squaredNorm() > reach * reach) continue;
      k.x.push_back(field.centers[l].x());
      k.y.push_back(field.centers[l].y());
      k.z.push_back(field.centers[l].z());
      k.w.push_back(field.weights[l]);
    }
  }
  if (k.w.empty() || field.alpha == 0.0) return result;
  std::vector<int> all(k.w.size());
  for (std::size_t l = 0; l < all.size(); ++l) all[l] = static_cast<int>(l);

  Integrator integ(k, field.beta, center, p, options);
  // |children - parent| estimates the parent's error. For a smooth integrand the children's sum,
  // which is the value kept, is better by up to 2^6 (degree-5 rule, edges halved); 1/8 keeps a
  // margin for the pre-asymptotic regime (tetrahedra large against sigma, or steep far tails).
  // With an exclusion the integrand is discontinuous and children gain only ~2x: no credit.
  const double credit = options.exclude != nullptr ? 1.0 : 1.0 / 8.0;
  auto error_of = [&](const Moments& d) {
    return credit * std::max({std::abs(d[0]), d.segment<3>(1).norm() * inv_radius,
                              std::abs(d[4]) * inv_cost_scale});
  };
  // The tolerance on the mass error, in units of alpha (abs_tol is on the mass, which has it).
  auto tolerance = [&](double mass) {
    return std::max(options.rel_tol * std::abs(mass), options.abs_tol / std::abs(field.alpha));
  };
  // Below the cell level, Gaussians are culled against a share of the tolerance rather than at a
  // fixed distance, so that a cell whose whole mass comes from distant Gaussians keeps them
  // wherever they matter. Along any chain of nested regions the dropped density bounds sum to at
  // most kCullShare * tolerance / volume, so over the cell the dropped mass is at most
  // kCullShare * tolerance.
  // The mass estimate behind the budget is capped by the Gaussians' total mass, because a coarse
  // rule with a node on a narrow peak can overestimate it by orders of magnitude.
  constexpr double kCullShare = 0.1;
  double mass_cap = 0.0;
  for (double w : k.w) mass_cap += std::abs(w);
  mass_cap *= std::pow(kPi / field.beta, 1.5);
  auto cull_budget = [&](double mass) {
    return kCullShare * tolerance(std::min(std::abs(mass), mass_cap)) / volume;
  };

  std::vector<Region> regions;
  std::vector<std::size_t> heap;  // indices of splittable regions, max-heap on error
  auto heap_less = [&](std::size_t a, std::size_t b) {
    return regions[a].error < regions[b].error;
  };
  double heap_error = 0.0;
  Moments running = Moments::Zero();

  // A region for tetrahedron t at depth d whose own rule value is known: evaluate its children.
  // While a region is large against sigma, a Gaussian centred in it can fall between all the
  // nodes of both the parent and the children, and |children - parent| would not see it. So a
  // region of radius above kResolve sigma has at least the mass of the Gaussians centred within
  // sigma of its sphere as error, which splits it (tolerance permitting) until the children's
  // nodes are at most ~2 sigma apart. Sums of many overlapping Gaussians do not need this, but
  // telling them apart from isolated peaks is not worth the risk.
  constexpr double kResolve = 5.0;
  const double gaussian_mass = std::pow(kPi / field.beta, 1.5);
  auto make_region = [&](const Tetrahedron& t, int depth, const Moments& own,
                         Integrator::Culled culled, double dropped_before) {
    std::vector<int> gaussians = std::move(culled.kept);
    Region r;
    r.tet = t;
    r.depth = depth;
    r.dropped = dropped_before + culled.dropped;
    if (!gaussians.empty()) {
      const auto children = subdivide(t);
      integ.evaluate(children.data(), kChildren, gaussians, r.child_values.data());
    } else {
      for (auto& v : r.child_values) v.setZero();
    }
    for (const auto& v : r.child_values) r.value += v;
    r.error = error_of(r.value - own);
    if (tet_sphere(t).radius > kResolve * sigma) {
      r.error = std::max(r.error, culled.near_weight * gaussian_mass);
    }
    const bool splittable = depth + 2 <= options.max_depth && !gaussians.empty();
    if (splittable) r.gaussians = std::move(gaussians);
    running += r.value;
    regions.push_back(std::move(r));
    if (splittable) {
      heap.push_back(regions.size() - 1);
      std::push_heap(heap.begin(), heap.end(), heap_less);
      heap_error += regions.back().error;
    }
  };

  // First pass: the rule on every tetrahedron with all the cell's Gaussians gives a mass
  // estimate for the culling budget; then each becomes a region.
  std::vector<Moments> own(tets.size());
  integ.evaluate(tets.data(), static_cast<int>(tets.size()), all, own.data());
  Moments first_pass = Moments::Zero();
  for (const Moments& m : own) first_pass += m;
  regions.reserve(4 * tets.size());
  for (std::size_t i = 0; i < tets.size(); ++i) {
    make_region(tets[i], 0, own[i], integ.cull(all, tet_sphere(tets[i]), cull_budget(first_pass[0])),
                0.0);
  }

  const std::size_t split_cost =
      static_cast<std::size_t>(kChildren * kChildren) * tetrahedron_rule().weights.size();
  while (!heap.empty()) {
    const double tol = tolerance(running[0]);
    if (heap_error <= tol) {
      // The running sum drifts with many additions and removals; confirm exactly.
      heap_error = 0.0;
      for (std::size_t i : heap) heap_error += regions[i].error;
      if (heap_error <= tol) break;
    }
    if (integ.points() + split_cost > options.max_points) break;
    std::pop_heap(heap.begin(), heap.end(), heap_less);
    const std::size_t idx = heap.back();
    heap.pop_back();
    Region& parent = regions[idx];
    parent.live = false;
    const double budget = std::max(0.0, cull_budget(running[0]) - parent.dropped);
    heap_error -= parent.error;
    running -= parent.value;
    const Tetrahedron tet = parent.tet;
    const int depth = parent.depth;
    const double dropped = parent.dropped;
    const std::vector<int> g = std::move(parent.gaussians);
    const std::array<Moments, kChildren> child_own = parent.child_values;
    // `parent` may dangle from here on: make_region grows `regions`.
    const auto children = subdivide(tet);
    for (int c = 0; c < kChildren; ++c) {
      make_region(children[c], depth + 1, child_own[c], integ.cull(g, tet_sphere(children[c]), budget),
                  dropped);
    }
  }

  Moments total = Moments::Zero();
  double error = 0.0;
  for (const Region& r : regions) {
    if (!r.live) continue;
    total += r.value;
    error += r.error;
  }
  const double a = field.alpha;
  result.mass = a * total[0];  // eq. (11)
  result.first_moment = a * (total.segment<3>(1) + total[0] * center);
  result.cost = a * total[4];  // the cell's term of eq. (9), f = |q - p|^2 / 2
  result.error_estimate = std::abs(a) * error;
  result.points = integ.points();
  result.kernel_evaluations = integ.kernel_evaluations();
  return result;
}

CellIntegrals integrate_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                             const IntegrationOptions& options) {
  validate(field, options);
  if (cell.empty()) return {};
  return integrate_tetrahedra(cell.tetrahedra(), field, p, options);
}

}  // namespace uavinspect
