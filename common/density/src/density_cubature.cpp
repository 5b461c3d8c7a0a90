// The globally adaptive cubature of the density (12) over tetrahedra, eqs. (9) and (11): the
// method for cells with an exclusion set and for Gaussians much wider than the cell
// (density.cpp chooses).
//
// A "region" is a tetrahedron T whose value is the degree-5 rule applied to its 8
// midpoint-subdivision children, and whose error is the difference between that and the rule
// applied to T itself. Regions are kept in a max-heap on the error; the worst is split into its 8
// children (whose rule values are already known) until the summed error meets the tolerance.
// Gaussians are culled once against the cell's bounding sphere (fixed cutoff), then in every
// region against a share of the tolerance; the survivors are handed down to its children.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "density_parts.hpp"

namespace uavinspect::density_parts {
namespace {

// The moments integrated per tetrahedron: mass, first moment about the cell centre c, cost.
using Moments = Eigen::Matrix<double, 5, 1>;

constexpr int kChildren = 8;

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
        const Vec3 x =
            lam[0] * tets[i][0] + lam[1] * tets[i][1] + lam[2] * tets[i][2] + lam[3] * tets[i][3];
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
      all_excluded =
          std::all_of(excluded_.begin(), excluded_.begin() + np, [](char e) { return e != 0; });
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

// The cell's centre (volume-weighted centroid), its bounding radius about it, and the normalisers
// that put the first moment and the cost in mass units for the error measure.
struct CellFrame {
  double volume = 0.0;
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
  double inv_radius = 0.0;
  double inv_cost_scale = 0.0;
};

CellFrame cell_frame(const std::vector<Tetrahedron>& tets, const std::vector<double>& volumes,
                     const Vec3& p) {
  CellFrame f;
  for (std::size_t i = 0; i < tets.size(); ++i) {
    f.volume += volumes[i];
    f.center += volumes[i] * 0.25 * (tets[i][0] + tets[i][1] + tets[i][2] + tets[i][3]);
  }
  f.center /= f.volume;
  double radius2 = 0.0, reach_p2 = 0.0;
  for (const Tetrahedron& t : tets) {
    for (const Vec3& v : t) {
      radius2 = std::max(radius2, (v - f.center).squaredNorm());
      reach_p2 = std::max(reach_p2, (v - p).squaredNorm());
    }
  }
  f.radius = std::sqrt(radius2);
  f.inv_radius = f.radius > 0.0 ? 1.0 / f.radius : 0.0;
  f.inv_cost_scale = reach_p2 > 0.0 ? 2.0 / reach_p2 : 0.0;
  return f;
}

// Cell-level cull: the Gaussians centred within `reach` of the centre; zero weights (inspected
// targets) are dropped here.
Kernels cell_kernels(const GaussianField& field, const Vec3& center, double reach) {
  Kernels k;
  for (std::size_t l = 0; l < field.centers.size(); ++l) {
    if (field.weights[l] == 0.0) continue;
    if ((field.centers[l] - center).squaredNorm() > reach * reach) continue;
    k.x.push_back(field.centers[l].x());
    k.y.push_back(field.centers[l].y());
    k.z.push_back(field.centers[l].z());
    k.w.push_back(field.weights[l]);
  }
  return k;
}

// The regions of one cell and the max-heap of those that may still be split.
class Refinement {
 public:
  Refinement(Integrator& integ, const Kernels& k, const GaussianField& field,
             const CellFrame& frame, const IntegrationOptions& o)
      : integ_(integ), field_(field), frame_(frame), o_(o) {
    // |children - parent| estimates the parent's error. For a smooth integrand the children's
    // sum, which is the value kept, is better by up to 2^6 (degree-5 rule, edges halved); 1/8
    // keeps a margin for the pre-asymptotic regime (tetrahedra large against sigma, or steep far
    // tails). With an exclusion the integrand is discontinuous and children gain only ~2x: no
    // credit.
    credit_ = o.exclude != nullptr ? 1.0 : 1.0 / 8.0;
    // The mass estimate behind the cull budget is capped by the Gaussians' total mass, because a
    // coarse rule with a node on a narrow peak can overestimate it by orders of magnitude.
    for (double w : k.w) mass_cap_ += std::abs(w);
    mass_cap_ *= std::pow(kPi / field.beta, 1.5);
    sigma_ = 1.0 / std::sqrt(2.0 * field.beta);
    gaussian_mass_ = std::pow(kPi / field.beta, 1.5);
  }

  // First pass: the rule on every tetrahedron with all the cell's Gaussians (`all`) gives a mass
  // estimate for the culling budget; then each becomes a region.
  void start(const std::vector<Tetrahedron>& tets, const std::vector<int>& all) {
    std::vector<Moments> own(tets.size());
    integ_.evaluate(tets.data(), static_cast<int>(tets.size()), all, own.data());
    Moments first_pass = Moments::Zero();
    for (const Moments& m : own) first_pass += m;
    regions_.reserve(4 * tets.size());
    for (std::size_t i = 0; i < tets.size(); ++i) {
      make_region(tets[i], 0, own[i],
                  integ_.cull(all, tet_sphere(tets[i]), cull_budget(first_pass[0])), 0.0);
    }
  }

  // Splits the worst region until the summed error meets the tolerance or the point budget is
  // spent.
  void refine() {
    const std::size_t split_cost =
        static_cast<std::size_t>(kChildren * kChildren) * tetrahedron_rule().weights.size();
    while (!heap_.empty()) {
      const double tol = tolerance(running_[0]);
      if (heap_error_ <= tol) {
        // The running sum drifts with many additions and removals; confirm exactly.
        heap_error_ = 0.0;
        for (std::size_t i : heap_) heap_error_ += regions_[i].error;
        if (heap_error_ <= tol) break;
      }
      if (integ_.points() + split_cost > o_.max_points) break;
      split_worst();
    }
  }

  // The sum of the live regions' values; *error their summed error.
  Moments total(double* error) const {
    Moments sum = Moments::Zero();
    *error = 0.0;
    for (const Region& r : regions_) {
      if (!r.live) continue;
      sum += r.value;
      *error += r.error;
    }
    return sum;
  }

 private:
  // While a region is large against sigma, a Gaussian centred in it can fall between all the
  // nodes of both the parent and the children, and |children - parent| would not see it. So a
  // region of radius above kResolve sigma has at least the mass of the Gaussians centred within
  // sigma of its sphere as error, which splits it (tolerance permitting) until the children's
  // nodes are at most ~2 sigma apart. Sums of many overlapping Gaussians do not need this, but
  // telling them apart from isolated peaks is not worth the risk.
  static constexpr double kResolve = 5.0;
  // Below the cell level, Gaussians are culled against a share of the tolerance rather than at a
  // fixed distance, so that a cell whose whole mass comes from distant Gaussians keeps them
  // wherever they matter. Along any chain of nested regions the dropped density bounds sum to at
  // most kCullShare * tolerance / volume, so over the cell the dropped mass is at most
  // kCullShare * tolerance.
  static constexpr double kCullShare = 0.1;

  double error_of(const Moments& d) const {
    return credit_ * std::max({std::abs(d[0]), d.segment<3>(1).norm() * frame_.inv_radius,
                               std::abs(d[4]) * frame_.inv_cost_scale});
  }
  // The tolerance on the mass error, in units of alpha (abs_tol is on the mass, which has it).
  double tolerance(double mass) const {
    return std::max(o_.rel_tol * std::abs(mass), o_.abs_tol / std::abs(field_.alpha));
  }
  double cull_budget(double mass) const {
    return kCullShare * tolerance(std::min(std::abs(mass), mass_cap_)) / frame_.volume;
  }
  bool heap_less(std::size_t a, std::size_t b) const {
    return regions_[a].error < regions_[b].error;
  }

  // A region for tetrahedron t at depth d whose own rule value is known: evaluate its children.
  void make_region(const Tetrahedron& t, int depth, const Moments& own, Integrator::Culled culled,
                   double dropped_before) {
    std::vector<int> gaussians = std::move(culled.kept);
    Region r;
    r.tet = t;
    r.depth = depth;
    r.dropped = dropped_before + culled.dropped;
    if (!gaussians.empty()) {
      const auto children = subdivide(t);
      integ_.evaluate(children.data(), kChildren, gaussians, r.child_values.data());
    } else {
      for (auto& v : r.child_values) v.setZero();
    }
    for (const auto& v : r.child_values) r.value += v;
    r.error = error_of(r.value - own);
    if (tet_sphere(t).radius > kResolve * sigma_) {
      r.error = std::max(r.error, culled.near_weight * gaussian_mass_);
    }
    const bool splittable = depth + 2 <= o_.max_depth && !gaussians.empty();
    if (splittable) r.gaussians = std::move(gaussians);
    running_ += r.value;
    regions_.push_back(std::move(r));
    if (splittable) {
      heap_.push_back(regions_.size() - 1);
      std::push_heap(heap_.begin(), heap_.end(),
                     [this](std::size_t a, std::size_t b) { return heap_less(a, b); });
      heap_error_ += regions_.back().error;
    }
  }

  // Replaces the region with the largest error by its 8 children.
  void split_worst() {
    std::pop_heap(heap_.begin(), heap_.end(),
                  [this](std::size_t a, std::size_t b) { return heap_less(a, b); });
    const std::size_t idx = heap_.back();
    heap_.pop_back();
    Region& parent = regions_[idx];
    parent.live = false;
    const double budget = std::max(0.0, cull_budget(running_[0]) - parent.dropped);
    heap_error_ -= parent.error;
    running_ -= parent.value;
    const Tetrahedron tet = parent.tet;
    const int depth = parent.depth;
    const double dropped = parent.dropped;
    const std::vector<int> g = std::move(parent.gaussians);
    const std::array<Moments, kChildren> child_own = parent.child_values;
    // `parent` may dangle from here on: make_region grows `regions_`.
    const auto children = subdivide(tet);
    for (int c = 0; c < kChildren; ++c) {
      make_region(children[c], depth + 1, child_own[c],
                  integ_.cull(g, tet_sphere(children[c]), budget), dropped);
    }
  }

  Integrator& integ_;
  const GaussianField& field_;
  const CellFrame& frame_;
  const IntegrationOptions& o_;
  double credit_ = 1.0, mass_cap_ = 0.0, sigma_ = 0.0, gaussian_mass_ = 0.0;
  std::vector<Region> regions_;
  std::vector<std::size_t> heap_;  // indices of splittable regions, max-heap on error
  double heap_error_ = 0.0;
  Moments running_ = Moments::Zero();
};

}  // namespace

CellIntegrals cubature(const std::vector<Tetrahedron>& tets, const std::vector<double>& volumes,
                       const GaussianField& field, const Vec3& p,
                       const IntegrationOptions& options) {
  CellIntegrals result;
  const CellFrame frame = cell_frame(tets, volumes, p);
  const double sigma = 1.0 / std::sqrt(2.0 * field.beta);
  const double cutoff = options.cutoff_sigmas * sigma;
  const Kernels k = cell_kernels(field, frame.center, frame.radius + cutoff);
  if (k.w.empty() || field.alpha == 0.0) return result;
  std::vector<int> all(k.w.size());
  for (std::size_t l = 0; l < all.size(); ++l) all[l] = static_cast<int>(l);

  Integrator integ(k, field.beta, frame.center, p, options);
  Refinement refinement(integ, k, field, frame, options);
  refinement.start(tets, all);
  refinement.refine();
  double error = 0.0;
  const Moments total = refinement.total(&error);
  const double a = field.alpha;
  result.mass = a * total[0];  // eq. (11)
  result.first_moment = a * (total.segment<3>(1) + total[0] * frame.center);
  result.cost = a * total[4];  // the cell's term of eq. (9), f = |q - p|^2 / 2
  result.error_estimate = std::abs(a) * error;
  result.points = integ.points();
  result.kernel_evaluations = integ.kernel_evaluations();
  return result;
}

}  // namespace uavinspect::density_parts
