#include "live_view.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "viewer.hpp"

namespace uavinspect::launcher {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

runfiles::P3 p3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// The page's meta for a run that has not ended (docs/viewer.md, the data document).
json live_meta(const Scenario& w, const RunOptions& o) {
  const ScenarioConfig& c = w.config;
  return {{"run", fs::path(o.out).lexically_normal().filename().string()},
          {"runner", "distributed-" + o.mode},
          {"law", to_string(c.law)},
          {"config", c.source},
          {"inspection_rule", to_string(c.inspection_rule)},
          {"inspection_distance_m", w.inspection_radius},
          {"uav_count", c.uav_count},
          {"dt_s", c.dt},
          {"end_time_s", 0.0},
          {"time_limit_s", c.time_limit},
          {"completeness_percent", 0.0},
          {"complete", false},
          {"mission_time_s", nullptr},
          {"stalled", false},
          {"live", true},
          {"region", {{"lo", p3(c.region.lo)}, {"hi", p3(c.region.hi)}}}};
}

std::string init_json(const Scenario& w, const RunOptions& o) {
  runfiles::Mesh mesh;
  for (const Vec3& v : w.mesh.vertices) mesh.vertices.push_back(p3(v));
  for (const auto& f : w.mesh.faces) {
    mesh.faces.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                          static_cast<std::size_t>(f[2])});
  }
  std::vector<runfiles::Target> targets(w.targets.size());
  for (std::size_t l = 0; l < targets.size(); ++l) {
    targets[l].centre = l >= w.targets.vertex_count;
    targets[l].q = p3(w.targets.points[l]);
    targets[l].reachable = w.routing ? (w.routing->reachable(l) ? 1 : 0) : -1;
  }
  return viewer::live_init_json(live_meta(w, o), mesh, targets);
}

}  // namespace

LiveView::LiveView(const std::shared_ptr<const Scenario>& world, const RunOptions& o)
    : server_(o.view_port), feed_(world->config.region, world->config.uav_count) {
  const std::string title = fs::path(o.out).lexically_normal().filename().string() + " (" +
                            std::to_string(world->config.uav_count) + " UAVs, law " +
                            to_string(world->config.law) + ", live)";
  server_.start(viewer::live_viewer_html(title, server_.origin()), init_json(*world, o));
}

void LiveView::on_truth(const runtime::TruthMsg& m) { server_.push(feed_.frame(m)); }

void LiveView::finish(const fs::path& summary_file) {
  json summary = nullptr;
  std::ifstream f(summary_file);
  try {
    if (f) summary = json::parse(f);
  } catch (const std::exception&) {
    summary = nullptr;  // the launcher reported it already
  }
  server_.end(summary.dump());
  server_.stop(std::chrono::seconds(2));
}

}  // namespace uavinspect::launcher
