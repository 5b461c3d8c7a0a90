// The Gaussian density of eq. (12) and its integrals over a Voronoi cell, eqs. (9) and (11): the
// checks, the choice of method and the cubature rule. The methods: density_analytic.cpp (the
// semi-analytic integration, the default when nothing is excluded) and density_cubature.cpp (the
// adaptive cubature over tetrahedra).
#include "uavinspect/density/density.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "density_parts.hpp"

namespace uavinspect {
namespace {

using namespace density_parts;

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
  if (!(o.tail_tol >= 0.0)) bad_input("IntegrationOptions.tail_tol", o.tail_tol, ">= 0");
  if (!(o.cutoff_sigmas > 0.0)) {
    bad_input("IntegrationOptions.cutoff_sigmas", o.cutoff_sigmas, "> 0");
  }
  if (o.method == IntegrationMethod::kAnalytic && o.exclude != nullptr) {
    throw InputError(
        "density integration: IntegrationOptions.method = kAnalytic with an exclusion set: "
        "expected kAuto or kCubature (the analytic method integrates over the whole cell)");
  }
}

// True when the Gaussians are too wide for the semi-analytic method on one of the tetrahedra.
bool any_wide(const std::vector<Tetrahedron>& tetrahedra, const GaussianField& field,
              const IntegrationOptions& options) {
  bool wide = false;
  for (const Tetrahedron& t : tetrahedra) {
    double d = 0.0;
    for (const Vec3& a : t)
      for (const Vec3& b : t) d = std::max(d, (a - b).norm());
    wide = wide || (tet_volume(t) > 0.0 && wide_gaussians(field.beta, d, options.rel_tol));
  }
  return wide;
}

// The semi-analytic method on each tetrahedron as a polytope, added up.
CellIntegrals analytic_tetrahedra(const std::vector<Tetrahedron>& tetrahedra,
                                  const GaussianField& field, const Vec3& p,
                                  const IntegrationOptions& options) {
  CellIntegrals result;
  for (const Tetrahedron& t : tetrahedra) {
    if (tet_volume(t) == 0.0) continue;
    const CellIntegrals r = analytic_cell(tetrahedron_polytope(t), field, p, options);
    result.mass += r.mass;
    result.first_moment += r.first_moment;
    result.cost += r.cost;
    result.error_estimate += r.error_estimate;
    result.points += r.points;
    result.kernel_evaluations += r.kernel_evaluations;
  }
  return result;
}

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
  if (options.method == IntegrationMethod::kAnalytic && !any_wide(tetrahedra, field, options)) {
    return analytic_tetrahedra(tetrahedra, field, p, options);
  }
  std::vector<Tetrahedron> tets;
  std::vector<double> volumes;
  for (const Tetrahedron& t : tetrahedra) {
    const double v = tet_volume(t);
    if (v > 0.0) tets.push_back(t), volumes.push_back(v);
  }
  if (tets.empty()) return {};
  return cubature(tets, volumes, field, p, options);
}

CellIntegrals integrate_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                             const IntegrationOptions& options) {
  validate(field, options);
  if (cell.empty()) return {};
  const bool wide = wide_gaussians(field.beta, cell.diameter(), options.rel_tol);
  const bool analytic =
      !wide && (options.method == IntegrationMethod::kAnalytic ||
                (options.method == IntegrationMethod::kAuto && options.exclude == nullptr));
  if (analytic) return analytic_cell(cell, field, p, options);
  IntegrationOptions cubature = options;
  cubature.method = IntegrationMethod::kCubature;
  return integrate_tetrahedra(cell.tetrahedra(), field, p, cubature);
}

}  // namespace uavinspect
