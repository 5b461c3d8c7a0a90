#include "uavinspect/world.hpp"

#include "uavinspect/inspection.hpp"

namespace uavinspect {

std::shared_ptr<const World> World::build(const ScenarioConfig& config) {
  auto w = std::make_shared<World>();
  w->config = config;
  w->mesh = load_object(config, &w->mesh_report);
  w->targets = make_targets(w->mesh);
  w->projected = project_targets(w->targets, config.projection_offset);
  w->surface = std::make_unique<SurfaceDistance>(w->mesh);
  w->starts = resolve_start_positions(config, *w->surface);
  w->inspection_radius = inspection_distance(config.inspection_rule, config.inspection_r);
  return w;
}

}  // namespace uavinspect
