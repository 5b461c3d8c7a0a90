#pragma once
/// @file routing.hpp Shared static map knowledge for the goal-seeking laws (complete, greedy,
/// centralised tour): a viewpoint per target, a sparse routing graph over the viewpoints and a
/// free-space lattice whose edges keep clearance from the real surface, and shortest paths on it.
///
/// The targets are known a priori to every UAV (paper Section IV), so each agent can build the
/// same graph from the same Scenario; nothing here depends on other UAVs. Memory is O(n k) for n
/// nodes and k neighbours per node (no n x n table), so 10^4 targets are fine.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "uavinspect/base/progress.hpp"
#include "uavinspect/camera/camera.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/object/object_model.hpp"

namespace uavinspect {

struct RoutingOptions {
  /// [m] every node and every edge keeps at least this distance to the surface (must exceed the
  /// safety margin so that tracking errors stay clear of it).
  double clearance = 5.0;
  /// [m] nodes are kept this far inside Q.
  double region_inset = 1.5;
  /// [m] a viewpoint must lie within this distance of its projected target (the inspection
  /// distance of eq. (13) times a safety factor below 1).
  double viewpoint_reach = 8.0;
  /// Fallbacks for targets with no viewpoint at (viewpoint_reach, clearance): a viewpoint up to
  /// this far from the projected point [m] ...
  double viewpoint_reach_max = 9.5;
  /// ... and down to this clearance [m] (at least the safety filter's floor). Such a node's edges
  /// need only keep the clearance of their ends.
  double min_clearance = 3.8;
  /// [m] spacing of the free-space lattice; 0 chooses max(10, cbrt(|Q| / 1500)).
  double lattice_spacing = 0.0;
  int neighbours = 12;    ///< k of the k-nearest candidate edges per node
  double max_edge = 0.0;  ///< [m] longest edge; 0 = 3 x lattice spacing
};

/// The camera rule's demand on a viewpoint (inspection.rule: camera): from it the camera,
/// pointed at the target, sees the surface point q_l (check_view without a pose: range band,
/// incidence, the gimbal's pitch range, line of sight).
struct ViewRequirement {
  CameraModel camera;
  std::span<const Vec3> points;   ///< q_l, one per target
  std::span<const Vec3> normals;  ///< n_l, unit, outward
};

/// A path from a free point through the graph: the node ids after the start, in order.
struct GraphPath {
  std::vector<int> nodes;
  double length = 0.0;  ///< [m] path cost start -> nodes (edge costs, see adjacent_lengths())
  [[nodiscard]] bool empty() const { return nodes.empty(); }
};

/// Single-source shortest paths from a free point (Dijkstra): dist[v] = +inf when v is not
/// reachable; parent[v] = -1 for nodes joined straight to the source.
struct ShortestPaths {
  Vec3 source = Vec3::Zero();
  std::vector<double> dist;
  std::vector<int> parent;
  /// The node path source -> v (empty when v is unreachable).
  [[nodiscard]] GraphPath path_to(int v) const;
};

/// Why a target has no reachable viewpoint (targets.csv `unreachable`, summary.json
/// `unreachable_by_reason`).
enum class Unreachable : std::uint8_t {
  kNo = 0,              ///< reachable
  kProjectionOutsideQ,  ///< no feasible viewpoint; its projection q̄ lies outside Q's inset
                        ///< (a face looking into the floor or out of Q)
  kNoClearance,         ///< no feasible viewpoint though q̄ is in Q: no point within reach keeps
                        ///< the clearance outside W (a concave part, a narrow gap)
  kPatchy,              ///< its viewpoint lies within 2.5 m of points inside() calls inside
  kEnclosed,            ///< its viewpoint lies in a cavity, not joined to the open space
  kOccluded,  ///< camera rule: points that keep the clearance exist, but from none of them
              ///< within reach of q̄, nor on the cone of allowed views of q, is q in sight
};
/// "projection_outside_q", "no_clearance", "patchy", "enclosed", "occluded" ("" for kNo).
const char* to_string(Unreachable u);

class RoutingGraph {
 public:
  /// Builds viewpoints for `projected` (one per target), the free-space lattice and the edges.
  /// `surface` must outlive the graph. Throws InputError for non-positive options. `progress`
  /// (optional) is told the stages viewpoints, lattice, edges and reachability with counts.
  /// `view` (the camera rule; its spans must outlive the constructor): a viewpoint must also see
  /// its target, searched first within reach of q̄, then on views of q at the allowed angles.
  RoutingGraph(const SurfaceDistance& surface, const Box& region, std::span<const Vec3> projected,
               const RoutingOptions& options, SetupProgress* progress = nullptr,
               const ViewRequirement* view = nullptr);

  [[nodiscard]] const RoutingOptions& options() const { return opt_; }
  [[nodiscard]] std::size_t target_count() const { return targets_; }
  /// All nodes: viewpoints of targets 0..target_count()-1, then lattice nodes.
  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  [[nodiscard]] const Vec3& node(int v) const { return nodes_[static_cast<std::size_t>(v)]; }
  /// Viewpoint of target l: its projected point moved (when needed) into Q's inset and out of
  /// the clearance zone: the feasible point nearest to the projected point, searched first within
  /// viewpoint_reach at `clearance`, then within viewpoint_reach_max, then at min_clearance.
  /// Feasible: inside Q's inset, at least the clearance from the surface, and outside W there and
  /// 1.5 m away along each axis (inside() of an open mesh can be patchy).
  [[nodiscard]] const Vec3& viewpoint(std::size_t l) const { return nodes_[l]; }
  /// False when no feasible viewpoint exists for target l, or its viewpoint lies in a cavity of
  /// the object: outside the graph's component with the most lattice nodes (the open space
  /// around the object). Such a target cannot be inspected safely.
  [[nodiscard]] bool reachable(std::size_t l) const { return valid_[l] != 0; }
  /// Why target l is not reachable (kNo when it is).
  [[nodiscard]] Unreachable unreachable_reason(std::size_t l) const {
    return static_cast<Unreachable>(why_[l]);
  }
  /// Targets that are not reachable(), in total and because their viewpoint is enclosed.
  [[nodiscard]] std::size_t unreachable_count() const;
  [[nodiscard]] std::size_t enclosed_count() const { return enclosed_; }
  /// Targets dropped because inside() is true somewhere within 2.5 m of their viewpoint (the
  /// inside of an open mesh can be patchy; a UAV there would keep braking).
  [[nodiscard]] std::size_t patchy_count() const { return patchy_; }
  /// Number of edges (each counted once).
  [[nodiscard]] std::size_t edge_count() const { return adj_target_.size() / 2; }
  /// Clearance node v was placed with (options().clearance, or less for a fallback viewpoint).
  [[nodiscard]] double node_clearance(int v) const {
    return node_clear_[static_cast<std::size_t>(v)];
  }
  /// Node ids adjacent to v and the edge costs [m]: the length, tripled for an edge that only
  /// keeps min_clearance.
  [[nodiscard]] std::span<const int> adjacent(int v) const;
  [[nodiscard]] std::span<const double> adjacent_lengths(int v) const;

  /// True when the segment a-b keeps at least `clearance` from the surface (exact: sphere tracing
  /// with the 1-Lipschitz distance), stays outside W (SurfaceDistance::inside() sampled every
  /// 0.5 m, which matters for open meshes whose inside is not enclosed by triangles), and both
  /// ends lie in Q shrunk by region_inset.
  [[nodiscard]] bool segment_clear(const Vec3& a, const Vec3& b, double clearance) const;
  [[nodiscard]] bool segment_clear(const Vec3& a, const Vec3& b) const {
    return segment_clear(a, b, opt_.clearance);
  }
  /// As segment_clear, without the condition on the ends (line of sight from anywhere in Q).
  [[nodiscard]] bool sight_clear(const Vec3& a, const Vec3& b, double clearance) const;
  /// Dijkstra from a free point x, joined to the nearest visible nodes (up to 8, searching out to
  /// 4 lattice spacings, then further). Cost O((n + e) log n).
  [[nodiscard]] ShortestPaths from_point(const Vec3& x) const;
  /// Dijkstra from node s (for all-pairs tables of small graphs).
  [[nodiscard]] std::vector<double> from_node(int s) const;
  /// Shortest path lengths from node s to each of `targets` (+inf when unreachable): Dijkstra
  /// that stops once every target is settled, so nearby targets cost little.
  [[nodiscard]] std::vector<double> distances_to(int s, std::span<const int> targets) const;
  /// Ids of valid nodes within `radius` of x, nearest first.
  [[nodiscard]] std::vector<int> nodes_near(const Vec3& x, double radius) const;

 private:
  /// Set-up progress, a stage per phase; advance() every 64 items (the reporter throttles).
  struct Stages {
    SetupProgress* progress = nullptr;
    void begin(const char* name, std::size_t total) const {
      if (progress != nullptr) progress->begin(name, total);
    }
    void advance(std::size_t done) const {
      if (progress != nullptr && done % 64 == 0) progress->advance(done);
    }
    void end(const std::string& counts) const {
      if (progress != nullptr) progress->end(counts);
    }
  };
  // The constructor's steps, in order.
  void resolve_options(const Box& region);
  void place_viewpoints(std::span<const Vec3> projected, const Stages& stages,
                        const ViewRequirement* view);
  void place_lattice(const Stages& stages);
  [[nodiscard]] std::vector<std::pair<int, int>> candidate_pairs(const Stages& stages) const;
  void connect(const std::vector<std::pair<int, int>>& pairs, const Stages& stages);
  /// Outside W, also at kInsideMargin along each axis; feasible adds Q's inset and a clearance.
  [[nodiscard]] bool outside_with_margin(const Vec3& x) const;
  [[nodiscard]] bool feasible(const Vec3& x, double clearance) const;
  /// The viewpoint for projected target q within `reach` keeping `clearance`, if any; with
  /// `view`, one that also sees target l.
  [[nodiscard]] std::optional<Vec3> nearest_feasible(const Vec3& q, const Vec3& c0, double reach,
                                                     double clearance, std::size_t l,
                                                     const ViewRequirement* view) const;
  /// The camera rule's second search: points q_l + rho w for directions w within the incidence
  /// cone and ranges rho in the band, nearest to q̄ first, keeping `clearance` and seeing q_l.
  [[nodiscard]] std::optional<Vec3> view_of_target(const Vec3& qbar, std::size_t l,
                                                   double clearance,
                                                   const ViewRequirement& view) const;
  [[nodiscard]] bool sees(const ViewRequirement* view, std::size_t l, const Vec3& x) const;
  void build_grid();
  /// Candidate edge ends of node v (see the constructor).
  [[nodiscard]] std::vector<int> edge_candidates(int v) const;
  [[nodiscard]] std::vector<int> nodes_near(const Vec3& x, double radius, bool lattice_only) const;
  void drop_enclosed();
  void drop_patchy(SetupProgress* progress);
  void dijkstra(std::vector<double>& dist, std::vector<int>& parent) const;
  /// The two halves of sight_clear: clearance by sphere tracing, inside() samples every 0.5 m.
  [[nodiscard]] bool keeps_clearance(const Vec3& a, const Vec3& b, double clearance) const;
  [[nodiscard]] bool outside_all_along(const Vec3& a, const Vec3& b) const;

  const SurfaceDistance* surface_;
  Box region_, inner_;
  RoutingOptions opt_;
  std::size_t targets_ = 0;
  std::size_t enclosed_ = 0;
  std::size_t patchy_ = 0;
  std::vector<Vec3> nodes_;
  std::vector<char> valid_;
  std::vector<std::uint8_t> why_;  ///< per target, an Unreachable
  std::vector<double> node_clear_;
  std::vector<std::size_t> adj_offset_;
  std::vector<int> adj_target_;
  std::vector<double> adj_length_;
  // Uniform grid over Q for neighbour searches.
  double cell_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::size_t> grid_offset_;
  std::vector<int> grid_nodes_;
  [[nodiscard]] Eigen::Vector3i cell_of(const Vec3& x) const;
};

}  // namespace uavinspect
