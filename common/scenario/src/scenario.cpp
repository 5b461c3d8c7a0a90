#include "uavinspect/scenario/scenario.hpp"

#include <cstdio>
#include <string>

#include "uavinspect/config/text.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/planning/complete_law.hpp"

namespace uavinspect {
namespace {

// Brackets one single-step stage with begin/end when a reporter is given.
template <class F, class C>
void stage(SetupProgress* progress, const std::string& name, F&& work, C&& counts) {
  if (progress != nullptr) progress->begin(name, 0);
  work();
  if (progress != nullptr) progress->end(counts());
}

std::string mesh_counts(const SurfaceMesh& m, const MeshReport& r) {
  return std::to_string(m.vertices.size()) + " vertices, " + std::to_string(m.faces.size()) +
         " faces (read " + std::to_string(r.input_vertices) + " / " +
         std::to_string(r.input_faces) + "; merged " +
         std::to_string(r.removed_duplicate_vertices) + " duplicate vertices, dropped " +
         std::to_string(r.removed_degenerate_faces) + " degenerate faces" +
         (r.reoriented ? ", reoriented" : "") + (r.closed ? ", closed)" : ", open)");
}

/// The inside rule for the object: an airborne scan's solid is all that lies under the surface
/// seen from above (docs/algorithm.md, "Inside the object"); otherwise the mesh's own
/// (inside_rule_of).
std::optional<InsideRule> inside_rule(const ScenarioConfig& config) {
  if (config.object.sensor_side == SensorSide::kAbove) return InsideRule::kCoveredFromAbove;
  return std::nullopt;
}

/// The reference mesh of an airborne scan is a model of the truth, open along the ground and
/// around courtyards: the parity of an upward ray (the winding number would call a courtyard's
/// air inside); otherwise its own rule.
std::optional<InsideRule> reference_inside_rule(const ScenarioConfig& config) {
  if (config.object.sensor_side == SensorSide::kAbove) return InsideRule::kUpwardParity;
  return std::nullopt;
}

/// The independent check of the target normals (orientation.hpp), against the object and, when
/// given, the reference mesh (whose surface index it builds).
void check_scenario_normals(Scenario& w) {
  const double probe = normals_probe(w.mesh);
  w.normals = check_normals(w.targets, w.projected, *w.surface, probe);
  if (w.reference_mesh) {
    w.reference =
        std::make_unique<SurfaceDistance>(*w.reference_mesh, reference_inside_rule(w.config));
    w.normals_reference = check_normals(w.targets, w.projected, *w.reference, probe);
  }
}

std::string normals_counts(const Scenario& w) {
  const auto line = [](const NormalsCheck& c) {
    return std::to_string(c.inward) + " of " + std::to_string(c.targets) +
           " target normals point into the solid, " + std::to_string(c.projected_inside) +
           " projected targets inside it";
  };
  char probe[32];
  std::snprintf(probe, sizeof probe, "%.3g", w.normals.probe);
  std::string s = line(w.normals) + " (probe " + probe + " m)";
  if (w.normals_reference) s += "; against the reference mesh: " + line(*w.normals_reference);
  return s;
}

}  // namespace

std::shared_ptr<const Scenario> Scenario::build(const ScenarioConfig& config,
                                                SetupProgress* progress) {
  auto w = std::make_shared<Scenario>();
  w->config = config;
  stage(
      progress, "load and repair",
      [&] {
        LoadedObject o = load_placed_object(config);
        w->mesh = std::move(o.mesh);
        w->mesh_report = std::move(o.report);
        w->orientation = std::move(o.orientation);
        w->reference_mesh = std::move(o.reference);
      },
      [&] {
        return mesh_counts(w->mesh, w->mesh_report) +
               (w->orientation.pieces.empty() ? "" : "; " + w->orientation.summary());
      });
  stage(
      progress, "targets",
      [&] {
        w->targets = make_targets(w->mesh);
        w->projected = project_targets(w->targets, config.projection_offset);
      },
      [&] { return std::to_string(w->targets.size()) + " targets"; });
  stage(
      progress, "surface index",
      [&] { w->surface = std::make_unique<SurfaceDistance>(w->mesh, inside_rule(config)); },
      [&] { return std::to_string(w->mesh.faces.size()) + " triangles"; });
  stage(
      progress, "normals check", [&] { check_scenario_normals(*w); },
      [&] { return normals_counts(*w); });
  w->starts = resolve_start_positions(config, *w->surface);
  w->inspection_radius = inspection_distance(config.inspection_rule, config.inspection_r);
  if (uses_goal_layer(config.law)) {
    const std::optional<ViewRequirement> view =
        view_requirement(config, w->targets.points, w->targets.normals);
    w->routing = std::make_shared<const RoutingGraph>(*w->surface, config.region, w->projected,
                                                      routing_options(config, w->inspection_radius),
                                                      progress, view ? &*view : nullptr);
    if (config.law == LawVariant::kCentralisedTour) {
      std::size_t reachable = 0;
      for (std::size_t l = 0; l < w->targets.size(); ++l) reachable += w->routing->reachable(l);
      check_tour_size(config, reachable, TourOptions{}.max_targets);
      stage(
          progress, "tour",
          [&] {
            w->tour =
                std::make_shared<const TourPlan>(plan_centralised_tours(*w->routing, w->starts));
          },
          [&] { return std::to_string(w->starts.size()) + " routes"; });
    }
  }
  return w;
}

void check_tour_size(const ScenarioConfig& config, std::size_t reachable, std::size_t limit) {
  if (reachable <= limit) return;
  const std::string coarser =
      config.object.kind == ObjectKind::kPointCloud
          ? "a lower object.max_points (the cloud is thinned to it before reconstruction)"
      : config.object.kind == ObjectKind::kMesh ? "a mesh with fewer faces"
                                                : "a smaller object";
  text::fail(config.source, "control.law", to_string(config.law),
             "at most " + std::to_string(limit) +
                 " reachable targets for the centralised tour baseline (its sparse planner is "
                 "measured up to that size); this object has " +
                 std::to_string(reachable) + ". Use control.law: complete, or " + coarser);
}

PlanningView Scenario::planning_view() const {
  return PlanningView{config,        *surface,   projected,      starts,         inspection_radius,
                      routing.get(), tour.get(), targets.points, targets.normals};
}

}  // namespace uavinspect
