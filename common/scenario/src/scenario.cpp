#include "uavinspect/scenario/scenario.hpp"

#include "uavinspect/planning/complete_law.hpp"
#include "uavinspect/paper/inspection.hpp"

namespace uavinspect {

std::shared_ptr<const Scenario> Scenario::build(const ScenarioConfig& config) {
  auto w = std::make_shared<Scenario>();
  w->config = config;
  w->mesh = load_object(config, &w->mesh_report);
  w->targets = make_targets(w->mesh);
  w->projected = project_targets(w->targets, config.projection_offset);
  w->surface = std::make_unique<SurfaceDistance>(w->mesh);
  w->starts = resolve_start_positions(config, *w->surface);
  w->inspection_radius = inspection_distance(config.inspection_rule, config.inspection_r);
  if (uses_goal_layer(config.law)) {
    w->routing = std::make_shared<const RoutingGraph>(*w->surface, config.region, w->projected,
                                                      routing_options(config, w->inspection_radius));
    if (config.law == LawVariant::kCentralisedTour) {
      w->tour = std::make_shared<const TourPlan>(plan_centralised_tours(*w->routing, w->starts));
    }
  }
  return w;
}

PlanningView Scenario::planning_view() const {
  return PlanningView{config, *surface, projected, starts, inspection_radius, routing.get(),
                      tour.get()};
}

}  // namespace uavinspect
