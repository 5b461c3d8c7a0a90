#pragma once
// The two integration methods behind integrate_cell() and integrate_tetrahedra() (density.cpp),
// private to the density component: the semi-analytic method (density_analytic.cpp) and the
// globally adaptive cubature over tetrahedra (density_cubature.cpp).
#include <cmath>
#include <numbers>
#include <vector>

#include "uavinspect/density/density.hpp"

namespace uavinspect::density_parts {

inline constexpr double kPi = std::numbers::pi;

inline double tet_volume(const Tetrahedron& t) {
  return std::abs((t[1] - t[0]).dot((t[2] - t[0]).cross(t[3] - t[0]))) / 6.0;
}

/// True when the Gaussians are so wide against a cell of this diameter that the semi-analytic
/// terms would lose the tolerance to rounding: the cubature is used there.
bool wide_gaussians(double beta, double diameter, double rel_tol);

/// A tetrahedron as a polytope: faces counter-clockwise seen from outside, outward planes.
ConvexPolytope tetrahedron_polytope(Tetrahedron t);

/// Integrals of the field over the cell by the semi-analytic method.
CellIntegrals analytic_cell(const ConvexPolytope& cell, const GaussianField& field, const Vec3& p,
                            const IntegrationOptions& options);

/// Integrals of the field over the union of `tets` (each of positive volume, `volumes` theirs)
/// by the adaptive cubature.
CellIntegrals cubature(const std::vector<Tetrahedron>& tets, const std::vector<double>& volumes,
                       const GaussianField& field, const Vec3& p,
                       const IntegrationOptions& options);

}  // namespace uavinspect::density_parts
