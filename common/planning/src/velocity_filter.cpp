// The safety filter's QP and limits (velocity_filter.hpp; docs/algorithm.md, "The complete law").
#include "uavinspect/planning/velocity_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace uavinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Solves the equality-constrained projection v = desired + A^T lambda, A v = b for the rows in
/// `rows` (1 to 3). Returns false when the normals are (nearly) dependent.
bool solve_active(const Vec3& desired, std::span<const VelocityConstraint> cs, const int* rows,
                  int m, Vec3& v) {
  const auto& c0 = cs[static_cast<std::size_t>(rows[0])];
  if (m == 1) {
    v = desired + (c0.bound - c0.normal.dot(desired)) * c0.normal;
    return true;
  }
  const auto& c1 = cs[static_cast<std::size_t>(rows[1])];
  if (m == 2) {
    Eigen::Matrix2d g;
    g << 1.0, c0.normal.dot(c1.normal), c0.normal.dot(c1.normal), 1.0;
    const double det = g.determinant();
    if (std::abs(det) < 1e-9) return false;
    const Eigen::Vector2d rhs(c0.bound - c0.normal.dot(desired), c1.bound - c1.normal.dot(desired));
    const Eigen::Vector2d lambda = g.inverse() * rhs;
    v = desired + lambda[0] * c0.normal + lambda[1] * c1.normal;
    return true;
  }
  const auto& c2 = cs[static_cast<std::size_t>(rows[2])];
  Eigen::Matrix3d a;
  a.row(0) = c0.normal.transpose();
  a.row(1) = c1.normal.transpose();
  a.row(2) = c2.normal.transpose();
  const double det = a.determinant();
  if (std::abs(det) < 1e-6) return false;
  // Three independent planes in 3D meet in one point.
  v = a.inverse() * Vec3(c0.bound, c1.bound, c2.bound);
  return true;
}

/// Exact projection onto the polyhedron (all constraints in `cs`), or false if it is empty.
bool project_exact(const Vec3& desired, std::span<const VelocityConstraint> cs, Vec3& out,
                   Vec3& least_bad, double& least_bad_violation) {
  constexpr double kTol = 1e-9;
  const auto consider = [&](const Vec3& v, double& best, bool& found) {
    const double viol = worst_violation(v, cs);
    if (viol < least_bad_violation) {
      least_bad_violation = viol;
      least_bad = v;
    }
    if (viol <= kTol) {
      const double dist = (v - desired).squaredNorm();
      if (dist < best) {
        best = dist;
        out = v;
        found = true;
      }
    }
  };
  double best = kInf;
  bool found = false;
  consider(desired, best, found);
  if (found) return true;
  const int m = static_cast<int>(cs.size());
  int rows[3];
  Vec3 v;
  for (int i = 0; i < m; ++i) {
    rows[0] = i;
    if (solve_active(desired, cs, rows, 1, v)) consider(v, best, found);
    for (int j = i + 1; j < m; ++j) {
      rows[1] = j;
      if (solve_active(desired, cs, rows, 2, v)) consider(v, best, found);
      for (int k = j + 1; k < m; ++k) {
        rows[2] = k;
        if (solve_active(desired, cs, rows, 3, v)) consider(v, best, found);
      }
    }
  }
  return found;
}

}  // namespace

double worst_violation(const Vec3& v, std::span<const VelocityConstraint> cs) {
  double w = 0.0;
  for (const auto& c : cs) w = std::max(w, c.bound - c.normal.dot(v));
  return w;
}

double approach_limit(double room, double decel) {
  if (room >= 0) return std::sqrt(2.0 * decel * room);
  return -std::min(2.0, 2.0 * -room);
}

Vec3 project_velocity(const Vec3& desired, std::span<const VelocityConstraint> constraints,
                      double v_max, bool* feasible) {
  std::vector<VelocityConstraint> cs(constraints.begin(), constraints.end());
  // Soft constraints in the order they are given up: smallest share first (stable).
  std::stable_sort(cs.begin(), cs.end(),
                   [](const VelocityConstraint& a, const VelocityConstraint& b) {
                     const double ka = a.hard ? 2.0 : a.share, kb = b.hard ? 2.0 : b.share;
                     return ka > kb;
                   });
  Vec3 out = desired, least_bad = desired;
  double least = kInf;
  bool ok = project_exact(desired, cs, out, least_bad, least);
  bool gave_up = false;
  while (!ok && !cs.empty() && !cs.back().hard) {
    cs.pop_back();
    gave_up = true;
    least = kInf;
    ok = project_exact(desired, cs, out, least_bad, least);
  }
  if (!ok) {
    out = least_bad;
    gave_up = true;
  }
  if (feasible != nullptr) *feasible = !gave_up;
  const double s = out.norm();
  if (s > v_max) out *= v_max / s;
  return out;
}

Vec3 limit_command(const Vec3& u, const Vec3& v, double v_max, double a_max, double dt) {
  Vec3 out = u;
  const double n = out.norm();
  if (n > a_max) out *= a_max / n;
  const Vec3 v_next = v + dt * out;
  const double s = v_next.norm();
  if (s > v_max && s > 0) {
    // Remove the part of the command that raises the speed beyond v_max.
    const Vec3 target = v_next * (v_max / s);
    out = (target - v) / dt;
    const double m = out.norm();
    if (m > a_max) out *= a_max / m;
  }
  return out;
}

}  // namespace uavinspect
