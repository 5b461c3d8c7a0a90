#pragma once
/// @file density.hpp The Gaussian density of eq. (12) and its integrals over a cell, eqs. (9), (11).
#include <functional>
#include <vector>

#include "uavinspect/polytope.hpp"

namespace uavinspect {

/// phi(q) = sum_l b_l alpha exp(-beta |q - qbar_l|^2), eq. (12). `weights` holds b_l (1 = still
/// to inspect, 0 = inspected); the complete law may use values in between.
struct GaussianField {
  std::vector<Vec3> centers;    ///< the projected targets qbar_l [m]
  std::vector<double> weights;  ///< b_l, same size as centers
  double alpha = 1.0;           ///< peak value [1]
  double beta = 0.0075;         ///< [1/m^2]

  [[nodiscard]] double operator()(const Vec3& q) const;
};

/// Optional exclusion of space from the integrals (the object's interior W, constraint (7c)).
/// Called with a batch of points; sets out[k] = true for points to exclude.
using ExclusionFn = std::function<void(const std::vector<Vec3>& points, std::vector<char>& out)>;

struct IntegrationOptions {
  double rel_tol = 1e-5;  ///< target relative error on the mass and first moment
  double abs_tol = 1e-12; ///< absolute floor on the mass error [1 * m^3]
  int max_depth = 6;      ///< maximum recursive subdivisions of a tetrahedron
  /// Gaussians farther than this many standard deviations from the cell are ignored
  /// (exp(-beta d^2) < 1e-12 at the default).
  double cutoff_sigmas = 7.5;
  const ExclusionFn* exclude = nullptr;  ///< nullptr: integrate over the whole cell (Q, the paper)
};

/// Integrals of phi over a cell, with respect to a reference point p (the UAV position).
struct CellIntegrals {
  double mass = 0.0;                       ///< M_V = int phi, eq. (11)
  Vec3 first_moment = Vec3::Zero();        ///< int q phi dq
  double cost = 0.0;                       ///< int 1/2 |q - p|^2 phi dq, the cell's term of eq. (9)
  /// C_V of eq. (11); when the mass is below `min_mass` returns `fallback` (documented choice:
  /// the caller passes the geometric centroid).
  [[nodiscard]] Vec3 centroid(const Vec3& fallback, double min_mass = 1e-300) const {
    return mass > min_mass ? Vec3(first_moment / mass) : fallback;
  }
};

CellIntegrals integrate_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                             const IntegrationOptions& options = {});

}  // namespace uavinspect
