#include "uavinspect/scenario/scenario.hpp"

#include <string>

#include "uavinspect/planning/complete_law.hpp"
#include "uavinspect/paper/inspection.hpp"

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

}  // namespace

std::shared_ptr<const Scenario> Scenario::build(const ScenarioConfig& config, SetupProgress* progress) {
  auto w = std::make_shared<Scenario>();
  w->config = config;
  stage(
      progress, "load and repair", [&] { w->mesh = load_object(config, &w->mesh_report); },
      [&] { return mesh_counts(w->mesh, w->mesh_report); });
  stage(
      progress, "targets",
      [&] {
        w->targets = make_targets(w->mesh);
        w->projected = project_targets(w->targets, config.projection_offset);
      },
      [&] { return std::to_string(w->targets.size()) + " targets"; });
  stage(
      progress, "surface index", [&] { w->surface = std::make_unique<SurfaceDistance>(w->mesh); },
      [&] { return std::to_string(w->mesh.faces.size()) + " triangles"; });
  w->starts = resolve_start_positions(config, *w->surface);
  w->inspection_radius = inspection_distance(config.inspection_rule, config.inspection_r);
  if (uses_goal_layer(config.law)) {
    w->routing = std::make_shared<const RoutingGraph>(*w->surface, config.region, w->projected,
                                                      routing_options(config, w->inspection_radius),
                                                      progress);
    if (config.law == LawVariant::kCentralisedTour) {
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

PlanningView Scenario::planning_view() const {
  return PlanningView{config, *surface, projected, starts, inspection_radius, routing.get(),
                      tour.get()};
}

}  // namespace uavinspect
