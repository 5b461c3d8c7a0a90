#pragma once
/// @file density.hpp The Gaussian density of eq. (12) and its integrals over a cell, eqs. (9),
/// (11).
///
/// Two methods (IntegrationOptions::method):
///
/// Semi-analytic (the default without an exclusion). Per Gaussian, the divergence theorem turns
/// the cell integrals of exp(-beta |q - c|^2), (q - c) exp(..) and |q - c|^2 exp(..) into
/// integrals over the faces; in polar coordinates about the foot point of c on each face plane
/// the radial integrals are closed-form (erfc), leaving 1-D integrals along the edges whose
/// integrands decay like exp(-beta r^2). These are done by Gauss-Legendre quadrature on pieces
/// sized from rel_tol; an edge's two faces share the nodes. Gaussians far outside the cell are
/// skipped, those deep inside contribute their closed-form totals. Cost: O(Gaussians near the
/// cell's boundary x edges within reach), ~0.2-0.8 ms for a Voronoi cell of the paper's scenario
/// with its 132 Gaussians. The derivation and the special cases (centres on faces, edges,
/// vertices) are in density.cpp.
///
/// Adaptive cubature (the reference, and the only method honouring an exclusion): globally
/// adaptive cubature on the cell's tetrahedra. Each tetrahedron is integrated
/// with a symmetric degree-5 rule (tetrahedron_rule()) and with the same rule on its 8
/// midpoint-subdivision children; the difference is the error estimate and the children's sum is
/// the value. The region with the largest error is split until the summed error is below
/// max(rel_tol * |M|, abs_tol), a region reaches max_depth, or max_points is spent. Gaussians are
/// culled first against the cell's bounding sphere at cutoff_sigmas, then, in each tetrahedron,
/// when their bound there is negligible against a tenth of the tolerance (so a cell whose whole
/// mass comes from distant Gaussians keeps them where they matter). Tetrahedra with a bounding
/// radius above 5 sigma that hold a Gaussian centre are split regardless of the estimate, so that
/// a peak narrower than the node spacing is not missed; this holds down to max_depth, i.e. for
/// sigma >= (radius of the cell's tetrahedra) / (5 * 2^(max_depth - 1)).
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "uavinspect/geometry/polytope.hpp"

namespace uavinspect {

/// phi(q) = sum_l b_l alpha exp(-beta |q - qbar_l|^2), eq. (12). `weights` holds b_l (1 = still
/// to inspect, 0 = inspected); the complete law may use values in between.
struct GaussianField {
  std::vector<Vec3> centers;    ///< the projected targets qbar_l [m]
  std::vector<double> weights;  ///< b_l, same size as centers
  double alpha = 1.0;           ///< peak value [1]
  double beta = 0.0075;         ///< [1/m^2]

  /// phi(q), every Gaussian included (no cutoff). Throws InputError when weights.size() differs
  /// from centers.size().
  [[nodiscard]] double operator()(const Vec3& q) const;
};

/// Optional exclusion of space from the integrals (the object's interior W, constraint (7c)).
/// Called with a batch of points; sets out[k] = true for points to exclude. `out` arrives sized
/// like `points` and all false. Excluded quadrature points get weight 0, which makes the
/// integrand discontinuous across the boundary of the excluded set: the cubature then converges
/// only to first order there, and the error estimate drives refinement down to max_depth (or
/// until max_points) in the tetrahedra the boundary crosses. The estimate is then pessimistic
/// (errors along the boundary largely cancel): rel_tol ~ 1e-2 gives ~1e-3 actual on a plane cut.
using ExclusionFn = std::function<void(const std::vector<Vec3>& points, std::vector<char>& out)>;

/// How the integrals are computed.
enum class IntegrationMethod {
  /// kAnalytic when nothing is excluded (IntegrationOptions::exclude == nullptr), else kCubature.
  kAuto,
  /// Semi-analytic, per Gaussian (see the file comment). Each Gaussian's integrals aim at
  /// rel_tol / 100 of its mass scale, (pi / beta)^{3/2} exp(-beta d^2) (d: its distance to the
  /// cell; scaled down by volume / (pi / beta)^{3/2} for cells smaller than a Gaussian), so the
  /// cell's relative error stays well below rel_tol; rel_tol is clamped to [1e-12, 0.1] for
  /// this (measured errors: ~1e-14 at 1e-12, ~1e-8 at 1e-3). abs_tol, max_depth and max_points
  /// do not apply. Cannot exclude space: with exclude set, integrate_cell throws InputError.
  /// For Gaussians much wider than the cell (sigma > max(1, (rel_tol / 3e-11)^{2/11}) times its
  /// diameter, e.g. 23 at rel_tol 1e-3) its terms cancel in rounding and the cubature is used.
  kAnalytic,
  /// Globally adaptive tetrahedral cubature (the reference; the only one honouring exclude).
  kCubature,
};

struct IntegrationOptions {
  IntegrationMethod method = IntegrationMethod::kAuto;
  /// Target relative error on the mass and first moment (both methods; see kAnalytic).
  double rel_tol = 1e-5;
  double abs_tol = 1e-12;  ///< cubature: absolute floor on the mass error [1 * m^3]
  /// Cubature: maximum recursive subdivisions of a tetrahedron: the finest tetrahedra evaluated
  /// have edges 2^-max_depth of the cell's own tetrahedra. Must be in [1, 12].
  int max_depth = 6;
  /// Gaussians farther than this many standard deviations (sigma = 1/sqrt(2 beta)) from the
  /// cell's bounding sphere (cubature) or from the cell itself (analytic) are ignored
  /// (exp(-beta d^2) < 1e-12 at the default). This is an absolute cut: a cell whose mass comes
  /// only from Gaussians near this distance loses accuracy. The analytic method also drops,
  /// per Gaussian, integrands below min(exp(-cutoff_sigmas^2 / 2), tolerance / 10) times their
  /// largest value on the cell, which is relative and costs no accuracy on nearly empty cells.
  double cutoff_sigmas = 7.5;
  /// Analytic: the tail cut. Gaussians are taken nearest first (by their distance beyond the
  /// cell's farthest face plane, in steps of sigma / 2), and the rest are skipped once their
  /// bounds on their mass over the cell (the mass of the half-space beyond that plane) add up to
  /// at most tail_tol times |the mass of those taken|; each skipped bound goes into
  /// error_estimate. So the skipped mass is at most tail_tol |M| (for weights of one sign), and
  /// C_V moves by at most ~tail_tol times the cell's diameter. 0: none skipped before the cutoff
  /// above (the sums are then those of every Gaussian, in their order). Must be >= 0.
  double tail_tol = 0.0;
  const ExclusionFn* exclude = nullptr;  ///< nullptr: integrate over the whole cell (Q, the paper)
  /// Cubature: budget of quadrature points per cell; refinement stops (with the best estimate so
  /// far) when the next split would exceed it. Bounds the work when exclude makes the tolerance
  /// unreachable.
  std::size_t max_points = 2'000'000;
};

/// Integrals of phi over a cell, with respect to a reference point p (the UAV position).
struct CellIntegrals {
  double mass = 0.0;                 ///< M_V = int phi, eq. (11)
  Vec3 first_moment = Vec3::Zero();  ///< int q phi dq
  double cost = 0.0;                 ///< int 1/2 |q - p|^2 phi dq, the cell's term of eq. (9)
  /// Estimated error, in mass units. Cubature: the sum over the final regions of
  /// max(|dM|, |d int (q - c) phi| / R, |dH| / (D^2 / 2)) (d: children minus parent, times 1/8,
  /// or times 1 with an exclusion), with c, R the centre and radius of the cell's bounding sphere
  /// and D the largest distance from p to the cell. Analytic: the sum over the Gaussians of
  /// alpha |b_l| times the error aimed at (see kAnalytic), or the bound on a skipped Gaussian's
  /// mass (half-space beyond its distance) or on what a whole one leaves outside (the mass
  /// beyond the ball of its depth); an a-priori figure, ~100 times the measured errors.
  double error_estimate = 0.0;
  /// Cubature: quadrature points at which phi was evaluated. Analytic: 1-D quadrature nodes
  /// along edges, each for one Gaussian.
  std::size_t points = 0;
  /// Cubature: (point, Gaussian) pairs evaluated, i.e. exp() calls. Analytic: as points.
  std::size_t kernel_evaluations = 0;
  /// C_V of eq. (11); when the mass is below `min_mass` returns `fallback` (documented choice:
  /// the caller passes the geometric centroid).
  [[nodiscard]] Vec3 centroid(const Vec3& fallback, double min_mass = 1e-300) const {
    return mass > min_mass ? Vec3(first_moment / mass) : fallback;
  }
};

/// Integrals of `field` over `cell` w.r.t. the UAV position p [m]: eqs. (9), (11), by
/// options.method (the cubature runs on cell.tetrahedra()). An empty cell gives zeros. Throws
/// InputError for inconsistent field sizes, beta <= 0, out-of-range options, or kAnalytic
/// together with an exclusion.
CellIntegrals integrate_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                             const IntegrationOptions& options = {});

using Tetrahedron = std::array<Vec3, 4>;

/// As integrate_cell, over the union of non-overlapping tetrahedra (any orientation; zero-volume
/// ones are skipped). kAuto means kCubature here, whose tolerance applies to the union as a
/// whole; kAnalytic integrates each tetrahedron as a polytope and adds them up.
CellIntegrals integrate_tetrahedra(const std::vector<Tetrahedron>& tetrahedra,
                                   const GaussianField& field, const Vec3& p,
                                   const IntegrationOptions& options = {});

/// A fully symmetric cubature rule on a tetrahedron: barycentric nodes and weights summing to 1
/// (multiply by the volume). Exact for polynomials up to `degree`.
struct TetrahedronRule {
  std::vector<std::array<double, 4>> nodes;
  std::vector<double> weights;
  int degree = 0;
};

/// The 14-point, degree-5 rule used by the integrator (two 4-point orbits (a,a,a,1-3a) and one
/// 6-point orbit (b,b,1/2-b,1/2-b), all weights positive).
const TetrahedronRule& tetrahedron_rule();

}  // namespace uavinspect
