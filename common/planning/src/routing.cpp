// Routing graph over target viewpoints and a free-space lattice (docs/algorithm.md, "The complete
// law"): shared static map knowledge computed identically by every agent from the Scenario.
#include "uavinspect/planning/routing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace uavinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// [m] spacing of the inside() samples along a segment.
constexpr double kInsideStep = 0.5;
/// [m] nodes are outside W also at this offset along each axis.
constexpr double kInsideMargin = 1.5;
/// [m] radius of the ball a node must have free of inside-W points.
constexpr double kPatchRadius = 2.5;
/// Lattice nodes every node is offered as edge candidates (besides its k nearest).
constexpr int kLatticeLinks = 4;

/// Deterministic unit directions for the viewpoint search: the 26 lattice directions, then a
/// Fibonacci sphere of 48 more.
std::vector<Vec3> search_directions() {
  std::vector<Vec3> d;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) d.push_back(Vec3(x, y, z).normalized());
  constexpr int kFib = 48;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kFib; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kFib;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden * i;
    d.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return d;
}

}  // namespace

GraphPath ShortestPaths::path_to(int v) const {
  GraphPath p;
  if (v < 0 || static_cast<std::size_t>(v) >= dist.size() || !std::isfinite(dist[v])) return p;
  p.length = dist[static_cast<std::size_t>(v)];
  for (int x = v; x >= 0; x = parent[static_cast<std::size_t>(x)]) {
    p.nodes.push_back(x);
    if (p.nodes.size() > dist.size()) break;  // guard against a corrupt parent chain
  }
  std::reverse(p.nodes.begin(), p.nodes.end());
  return p;
}

RoutingGraph::RoutingGraph(const SurfaceDistance& surface, const Box& region,
                           std::span<const Vec3> projected, const RoutingOptions& options,
                           SetupProgress* progress, const ViewRequirement* view)
    : surface_(&surface), region_(region), opt_(options), targets_(projected.size()) {
  resolve_options(region);
  const Stages stages{progress};
  if (view && (view->points.size() != targets_ || view->normals.size() != targets_)) {
    throw InputError(
        "RoutingGraph: the camera rule's targets: expected one point and normal per "
        "projected target");
  }
  place_viewpoints(projected, stages, view);
  place_lattice(stages);
  build_grid();
  connect(candidate_pairs(stages), stages);
  stages.begin("reachability", nodes_.size());
  drop_patchy(progress);
  drop_enclosed();
  stages.end(std::to_string(targets_ - unreachable_count()) + " of " + std::to_string(targets_) +
             " targets reachable (" + std::to_string(patchy_) + " patchy, " +
             std::to_string(enclosed_) + " enclosed)");
}

void RoutingGraph::resolve_options(const Box& region) {
  if (!(opt_.clearance >= 0) || !(opt_.region_inset >= 0) || !(opt_.viewpoint_reach > 0) ||
      opt_.neighbours < 1 || !(opt_.lattice_spacing >= 0) || !(opt_.max_edge >= 0)) {
    throw InputError("RoutingGraph: options: value 'clearance " + std::to_string(opt_.clearance) +
                     ", inset " + std::to_string(opt_.region_inset) + ", reach " +
                     std::to_string(opt_.viewpoint_reach) + ", k " +
                     std::to_string(opt_.neighbours) +
                     "': expected clearance, inset, spacing, max_edge >= 0, reach > 0, k >= 1");
  }
  const Vec3 inset = Vec3::Constant(opt_.region_inset).cwiseMin(0.49 * region.size());
  inner_.lo = region.lo + inset;
  inner_.hi = region.hi - inset;
  if (opt_.lattice_spacing <= 0) {
    opt_.lattice_spacing = std::max(10.0, std::cbrt(region.volume() / 1500.0));
  }
  if (opt_.max_edge <= 0) opt_.max_edge = 3.0 * opt_.lattice_spacing;
}

bool RoutingGraph::outside_with_margin(const Vec3& x) const {
  // A node must be outside W with a margin: for open meshes inside() can be patchy (a scan's
  // openings, the gap under walls that stop short of the ground), and a node in such a pocket
  // would lead UAVs where the next step may be inside.
  if (surface_->inside(x)) return false;
  for (int k = 0; k < 3; ++k) {
    for (const double sgn : {-1.0, 1.0}) {
      Vec3 y = x;
      y[k] += sgn * kInsideMargin;
      if (surface_->inside(y)) return false;
    }
  }
  return true;
}

bool RoutingGraph::feasible(const Vec3& x, double clearance) const {
  return inner_.contains(x, 1e-9) && surface_->distance(x) >= clearance && outside_with_margin(x);
}

bool RoutingGraph::sees(const ViewRequirement* view, std::size_t l, const Vec3& x) const {
  return view == nullptr || check_view(view->camera, x, view->points[l], view->normals[l],
                                       std::nullopt, surface_) == ViewVerdict::kSeen;
}

std::optional<Vec3> RoutingGraph::nearest_feasible(const Vec3& q, const Vec3& c0, double reach,
                                                   double clearance, std::size_t l,
                                                   const ViewRequirement* view) const {
  // The projected target itself (clamped into the inset region) when it is feasible, else the
  // feasible point nearest to it on a fixed set of rays, at the smallest radius that works.
  static const std::vector<Vec3> dirs = search_directions();
  // (The view first: one segment query, cheaper than feasible()'s distance and inside() calls.)
  if ((c0 - q).norm() <= reach && sees(view, l, c0) && feasible(c0, clearance)) return c0;
  for (const double frac : {0.25, 0.5, 0.75, 0.875, 1.0}) {
    double best = kInf;
    Vec3 best_x = c0;
    for (const Vec3& d : dirs) {
      const Vec3 x = inner_.clamp(q + frac * reach * d);
      const double off = (x - q).norm();
      if (off > reach || off >= best) continue;
      if (sees(view, l, x) && feasible(x, clearance)) {
        best = off;
        best_x = x;
      }
    }
    if (std::isfinite(best)) return best_x;
  }
  return std::nullopt;
}

std::optional<Vec3> RoutingGraph::view_of_target(const Vec3& qbar, std::size_t l, double clearance,
                                                 const ViewRequirement& view) const {
  static const std::vector<Vec3> dirs = search_directions();
  const CameraModel& m = view.camera;
  const Vec3& q = view.points[l];
  const Vec3& n = view.normals[l];
  // Directions a little inside the incidence cone, ranges across the band.
  const double cos_max = std::cos(std::max(1.0, m.max_incidence_deg - 5.0) * M_PI / 180.0);
  double best = kInf;
  std::optional<Vec3> best_x;
  for (const double frac : {0.25, 0.4, 0.55, 0.7, 0.85}) {
    const double rho = m.d_min + frac * (m.d_max - m.d_min);
    for (const Vec3& w : dirs) {
      if (w.dot(n) < cos_max) continue;
      const Vec3 x = q + rho * w;
      const double off = (x - qbar).norm();
      if (off >= best || !inner_.contains(x, 0.0)) continue;
      if (sees(&view, l, x) && feasible(x, clearance)) {
        best = off;
        best_x = x;
      }
    }
  }
  return best_x;
}

void RoutingGraph::place_viewpoints(std::span<const Vec3> projected, const Stages& stages,
                                    const ViewRequirement* view) {
  // Viewpoints, one per target: tiers of (reach, clearance) from the preferred one to the
  // fallbacks; a target none of them serves keeps an invalid node at its clamped position.
  const double reach_max = std::max(opt_.viewpoint_reach, opt_.viewpoint_reach_max);
  const double low = std::min(opt_.clearance, opt_.min_clearance);
  const std::array<std::pair<double, double>, 3> tiers{
      {{opt_.viewpoint_reach, opt_.clearance}, {reach_max, opt_.clearance}, {reach_max, low}}};
  nodes_.reserve(targets_);
  valid_.reserve(targets_);
  why_.reserve(targets_);
  node_clear_.reserve(targets_);
  stages.begin("viewpoints", targets_);
  for (std::size_t l = 0; l < projected.size(); ++l) {
    const Vec3& q = projected[l];
    stages.advance(nodes_.size());
    const Vec3 c0 = inner_.clamp(q);
    bool found = false;
    for (const auto& [reach, clearance] : tiers) {
      if (const std::optional<Vec3> x = nearest_feasible(q, c0, reach, clearance, l, view)) {
        nodes_.push_back(*x);
        node_clear_.push_back(clearance);
        found = true;
        break;
      }
    }
    // The camera rule: a view of q from elsewhere on its cone of allowed views.
    for (const double clearance : {opt_.clearance, low}) {
      if (found || view == nullptr) break;
      if (const std::optional<Vec3> x = view_of_target(q, l, clearance, *view)) {
        nodes_.push_back(*x);
        node_clear_.push_back(clearance);
        found = true;
      }
    }
    // Occluded: a point that keeps the clearance exists (the radius rule's search finds one),
    // but none sees q.
    const bool occluded =
        !found && view != nullptr && nearest_feasible(q, c0, reach_max, low, l, nullptr);
    if (!found) {
      nodes_.push_back(c0);
      node_clear_.push_back(0.0);
    }
    valid_.push_back(found ? 1 : 0);
    const Unreachable why = found                     ? Unreachable::kNo
                            : occluded                ? Unreachable::kOccluded
                            : inner_.contains(q, 0.0) ? Unreachable::kNoClearance
                                                      : Unreachable::kProjectionOutsideQ;
    why_.push_back(static_cast<std::uint8_t>(why));
  }
  stages.end(std::to_string(std::count(valid_.begin(), valid_.end(), 1)) + " of " +
             std::to_string(targets_) + " targets with a viewpoint");
}

void RoutingGraph::place_lattice(const Stages& stages) {
  // Free-space lattice nodes (connectivity around and over the object).
  const Vec3 isz = inner_.size();
  Eigen::Vector3i n;
  for (int k = 0; k < 3; ++k) {
    n[k] = std::max(1, static_cast<int>(std::lround(isz[k] / opt_.lattice_spacing)));
  }
  const std::size_t total = static_cast<std::size_t>(n.x()) * n.y() * n.z();
  stages.begin("lattice", total);
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        stages.advance((static_cast<std::size_t>(i) * n.y() + j) * n.z() + k);
        const Vec3 x = inner_.lo + Vec3((i + 0.5) * isz.x() / n.x(), (j + 0.5) * isz.y() / n.y(),
                                        (k + 0.5) * isz.z() / n.z());
        if (feasible(x, opt_.clearance)) {
          nodes_.push_back(x);
          valid_.push_back(1);
          node_clear_.push_back(opt_.clearance);
        }
      }
  stages.end(std::to_string(nodes_.size() - targets_) + " of " + std::to_string(total) +
             " lattice nodes free");
}

std::vector<std::pair<int, int>> RoutingGraph::candidate_pairs(const Stages& stages) const {
  // Candidate edges: the k nearest valid nodes within max_edge of each valid node; each pair is
  // listed once, so its clearance is checked once.
  std::vector<std::pair<int, int>> pairs;
  const int nn = static_cast<int>(nodes_.size());
  stages.begin("edge candidates", nodes_.size());
  for (int v = 0; v < nn; ++v) {
    stages.advance(static_cast<std::size_t>(v));
    if (!valid_[static_cast<std::size_t>(v)]) continue;
    for (const int w : edge_candidates(v)) pairs.emplace_back(std::min(v, w), std::max(v, w));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  stages.end(std::to_string(pairs.size()) + " candidate edges");
  return pairs;
}

void RoutingGraph::connect(const std::vector<std::pair<int, int>>& pairs, const Stages& stages) {
  // The candidate pairs whose segment keeps its clearance become edges, stored as adjacency
  // lists in compressed-row form (each edge in both directions, in candidate order).
  std::vector<std::pair<int, int>> edges;
  edges.reserve(pairs.size());
  stages.begin("edges", pairs.size());
  std::size_t checked = 0;
  for (const auto& [a, b] : pairs) {
    stages.advance(checked++);
    // An edge keeps the planning clearance, or (to a fallback viewpoint) that of its ends.
    const double need = std::min(node_clear_[static_cast<std::size_t>(a)],
                                 node_clear_[static_cast<std::size_t>(b)]) -
                        0.05;
    if (segment_clear(node(a), node(b), need)) edges.emplace_back(a, b);
  }
  std::vector<std::size_t> degree(nodes_.size() + 1, 0);
  for (const auto& [a, b] : edges) {
    ++degree[static_cast<std::size_t>(a)];
    ++degree[static_cast<std::size_t>(b)];
  }
  adj_offset_.assign(nodes_.size() + 1, 0);
  for (std::size_t v = 0; v < nodes_.size(); ++v) adj_offset_[v + 1] = adj_offset_[v] + degree[v];
  adj_target_.assign(adj_offset_.back(), -1);
  adj_length_.assign(adj_offset_.back(), 0.0);
  std::vector<std::size_t> fill(adj_offset_.begin(), adj_offset_.end() - 1);
  for (const auto& [a, b] : edges) {
    const double len = (node(a) - node(b)).norm();
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    adj_target_[fill[ua]] = b;
    adj_length_[fill[ua]++] = len;
    adj_target_[fill[ub]] = a;
    adj_length_[fill[ub]++] = len;
  }
  stages.end(std::to_string(edges.size()) + " of " + std::to_string(pairs.size()) +
             " candidate edges clear");
}

std::vector<int> RoutingGraph::edge_candidates(int v) const {
  // The k nearest valid nodes of any kind and the kLatticeLinks nearest lattice nodes, within
  // max_edge, nearest first with ties by id (targets can be much denser than the lattice, and
  // their k nearest alone would form islands). Each search radius grows up to max_edge; a radius
  // that already holds enough nodes gives the same nearest ones as max_edge (every nearer node
  // is inside it), at a fraction of the cost where viewpoints are dense.
  std::vector<int> out;
  const auto nearest = [&](double radius, int count, bool lattice_only) {
    for (;; radius *= 2.0) {
      radius = std::min(radius, opt_.max_edge);
      const std::vector<int> near = nodes_near(node(v), radius, lattice_only);
      // v itself is among them (unless lattice_only and v is a viewpoint).
      const auto found = static_cast<int>(near.size()) -
                         (std::find(near.begin(), near.end(), v) != near.end() ? 1 : 0);
      if (found >= count || radius >= opt_.max_edge) {
        int taken = 0;
        for (const int w : near) {
          if (w == v) continue;
          if (taken++ >= count) break;
          out.push_back(w);
        }
        return;
      }
    }
  };
  nearest(0.25 * opt_.lattice_spacing, opt_.neighbours, false);
  nearest(opt_.lattice_spacing, kLatticeLinks, true);
  return out;
}

void RoutingGraph::drop_patchy(SetupProgress* progress) {
  // A node with any inside-W point within kPatchRadius (26 directions, two radii) lies where the
  // inside test of an open mesh is patchy (a scan's interior, under walls that stop short of the
  // ground): the safety filter would keep braking there. Such nodes are dropped.
  static const std::vector<Vec3> dirs = [] {
    std::vector<Vec3> d;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x != 0 || y != 0 || z != 0) d.push_back(Vec3(x, y, z).normalized());
    return d;
  }();
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    if (progress != nullptr && v % 64 == 0) progress->advance(v);
    if (!valid_[v]) continue;
    bool patchy = false;
    for (const double r : {0.5 * kPatchRadius, kPatchRadius}) {
      for (const Vec3& d : dirs) {
        if (surface_->inside(nodes_[v] + r * d)) {
          patchy = true;
          break;
        }
      }
      if (patchy) break;
    }
    if (patchy) {
      valid_[v] = 0;
      if (v < targets_) {
        ++patchy_;
        why_[v] = static_cast<std::uint8_t>(Unreachable::kPatchy);
      }
    }
  }
}

void RoutingGraph::drop_enclosed() {
  // Connected components of the graph; the one holding the most lattice nodes is the open space
  // around the object. A node outside it sits in a cavity of the object (e.g. a scan's interior
  // reached through openings narrower than min_clearance allows) and cannot be flown to.
  std::vector<int> comp(nodes_.size(), -1);
  std::vector<std::size_t> lattice_count;
  for (std::size_t s = 0; s < nodes_.size(); ++s) {
    if (!valid_[s] || comp[s] >= 0) continue;
    const int id = static_cast<int>(lattice_count.size());
    lattice_count.push_back(0);
    std::vector<int> queue{static_cast<int>(s)};
    comp[s] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto v = static_cast<std::size_t>(queue[head]);
      if (v >= targets_) ++lattice_count.back();
      for (const int w : adjacent(queue[head])) {
        if (comp[static_cast<std::size_t>(w)] < 0) {
          comp[static_cast<std::size_t>(w)] = id;
          queue.push_back(w);
        }
      }
    }
  }
  if (lattice_count.empty()) return;
  const int open = static_cast<int>(std::max_element(lattice_count.begin(), lattice_count.end()) -
                                    lattice_count.begin());
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    if (valid_[v] && comp[v] != open) {
      valid_[v] = 0;
      if (v < targets_) {
        ++enclosed_;
        why_[v] = static_cast<std::uint8_t>(Unreachable::kEnclosed);
      }
    }
  }
}

const char* to_string(Unreachable u) {
  switch (u) {
    case Unreachable::kProjectionOutsideQ:
      return "projection_outside_q";
    case Unreachable::kNoClearance:
      return "no_clearance";
    case Unreachable::kPatchy:
      return "patchy";
    case Unreachable::kEnclosed:
      return "enclosed";
    case Unreachable::kOccluded:
      return "occluded";
    case Unreachable::kNo:
      break;
  }
  return "";
}

std::size_t RoutingGraph::unreachable_count() const {
  return static_cast<std::size_t>(
      std::count(valid_.begin(), valid_.begin() + static_cast<std::ptrdiff_t>(targets_), 0));
}

std::span<const int> RoutingGraph::adjacent(int v) const {
  const auto u = static_cast<std::size_t>(v);
  return {adj_target_.data() + adj_offset_[u], adj_offset_[u + 1] - adj_offset_[u]};
}

std::span<const double> RoutingGraph::adjacent_lengths(int v) const {
  const auto u = static_cast<std::size_t>(v);
  return {adj_length_.data() + adj_offset_[u], adj_offset_[u + 1] - adj_offset_[u]};
}

Eigen::Vector3i RoutingGraph::cell_of(const Vec3& x) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) {
    const int i = static_cast<int>(std::floor((x[k] - region_.lo[k]) / cell_));
    c[k] = std::clamp(i, 0, dims_[k] - 1);
  }
  return c;
}

void RoutingGraph::build_grid() {
  cell_ = std::max(1.0, 0.5 * opt_.max_edge);
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::max(1, static_cast<int>(std::ceil(region_.size()[k] / cell_)));
  }
  const std::size_t cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  const auto index = [&](const Eigen::Vector3i& c) {
    return (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  };
  grid_offset_.assign(cells + 1, 0);
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    if (valid_[v]) ++grid_offset_[index(cell_of(nodes_[v])) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) grid_offset_[c + 1] += grid_offset_[c];
  grid_nodes_.assign(grid_offset_.back(), -1);
  std::vector<std::size_t> fill(grid_offset_.begin(), grid_offset_.end() - 1);
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    if (valid_[v]) grid_nodes_[fill[index(cell_of(nodes_[v]))]++] = static_cast<int>(v);
  }
}

std::vector<int> RoutingGraph::nodes_near(const Vec3& x, double radius) const {
  return nodes_near(x, radius, false);
}

std::vector<int> RoutingGraph::nodes_near(const Vec3& x, double radius, bool lattice_only) const {
  std::vector<std::pair<double, int>> found;
  const Eigen::Vector3i lo = cell_of(x - Vec3::Constant(radius));
  const Eigen::Vector3i hi = cell_of(x + Vec3::Constant(radius));
  const double r2 = radius * radius;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * dims_.y() + j) * dims_.x() + i;
        for (std::size_t e = grid_offset_[c]; e < grid_offset_[c + 1]; ++e) {
          const int v = grid_nodes_[e];
          if (lattice_only && static_cast<std::size_t>(v) < targets_) continue;
          const double d2 = (node(v) - x).squaredNorm();
          if (d2 <= r2) found.emplace_back(d2, v);
        }
      }
  std::sort(found.begin(), found.end());
  std::vector<int> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

bool RoutingGraph::segment_clear(const Vec3& a, const Vec3& b, double clearance) const {
  if (!inner_.contains(a, 1e-9) || !inner_.contains(b, 1e-9)) return false;
  return sight_clear(a, b, clearance);
}

bool RoutingGraph::sight_clear(const Vec3& a, const Vec3& b, double clearance) const {
  // Both tests must pass; the distance test goes first as it is much cheaper and most rejected
  // segments fail it (the answer does not depend on the order).
  return keeps_clearance(a, b, clearance) && outside_all_along(a, b);
}

bool RoutingGraph::outside_all_along(const Vec3& a, const Vec3& b) const {
  // Outside W all along: for an open mesh (a scan with openings) the inside test is not bounded
  // by the mesh alone, so a segment can leave the solid's complement far from any triangle;
  // sample it every kInsideStep metres.
  const Vec3 ab = b - a;
  const double len = ab.norm();
  const int samples = static_cast<int>(std::ceil(len / kInsideStep));
  for (int k = 0; k <= samples; ++k) {
    const double f = samples > 0 ? static_cast<double>(k) / samples : 0.0;
    if (surface_->inside(a + f * ab)) return false;
  }
  return true;
}

bool RoutingGraph::keeps_clearance(const Vec3& a, const Vec3& b, double clearance) const {
  // Sphere tracing: the distance is 1-Lipschitz, so from a point at distance d >= clearance every
  // point within d - clearance along the segment is at least `clearance` away. A step below 1 cm
  // (grazing) counts as blocked, which keeps the test conservative.
  const Vec3 ab = b - a;
  const double len = ab.norm();
  double t = 0.0;
  for (int it = 0; it < 100000; ++it) {
    const Vec3 x = len > 0 ? Vec3(a + (t / len) * ab) : a;
    const double d = surface_->distance(x);
    if (d < clearance) return false;
    const double step = d - clearance;
    if (t + step >= len) return true;
    if (step < 0.01) return false;
    t += step;
  }
  return false;
}

}  // namespace uavinspect
