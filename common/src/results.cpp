#include "uavinspect/results.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavinspect/inspection.hpp"

namespace uavinspect {
namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
double finite_or(double x, double fallback) { return std::isfinite(x) && x < 1e299 ? x : fallback; }

void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(file.string() + ": cannot write results file");
    out << text;
    if (!out) throw InputError(file.string() + ": write failed (disk full?)");
  }
  std::filesystem::rename(tmp, file);
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

std::string summary_json(const World& world, const MissionResult& r, const RunInfo& info) {
  const ScenarioConfig& c = world.config;
  const SafetyReport& s = r.safety;
  json j;
  j["runner"] = info.runner;
  j["config"] = c.source;
  j["law"] = to_string(c.law);
  j["inspection_rule"] = to_string(c.inspection_rule);
  j["inspection_distance_m"] = world.inspection_radius;
  j["uav_count"] = c.uav_count;
  j["targets"] = world.targets.size();
  j["dt_s"] = c.dt;
  j["steps"] = r.steps;
  j["end_time_s"] = r.end_time;
  j["completeness_percent"] = 100.0 * r.completeness;
  j["complete"] = r.complete;
  j["mission_time_s"] = r.mission_time >= 0 ? json(r.mission_time) : json(nullptr);
  j["stalled"] = r.stalled;
  if (r.reachable_targets >= 0) {
    j["reachable_targets"] = r.reachable_targets;
    j["reachable_completeness_percent"] = r.reachable_targets > 0
                                              ? 100.0 * static_cast<double>(r.reachable_inspected) /
                                                    static_cast<double>(r.reachable_targets)
                                              : 100.0;
    j["reachable_mission_time_s"] =
        r.reachable_mission_time >= 0 ? json(r.reachable_mission_time) : json(nullptr);
  } else {
    j["reachable_targets"] = nullptr;
    j["reachable_completeness_percent"] = nullptr;
    j["reachable_mission_time_s"] = nullptr;
  }
  j["diverged"] = r.diverged;
  j["peak_u_mps2"] = s.peak_accel;
  j["peak_v_mps"] = s.peak_speed;
  j["min_surface_distance_m"] = finite_or(s.min_clearance, 0.0);
  j["min_uav_separation_m"] =
      c.uav_count > 1 ? json(finite_or(s.min_separation, 0.0)) : json(nullptr);
  j["entered_object"] = s.entered_object;
  j["max_penetration_m"] = s.max_penetration;
  j["left_region"] = s.left_region;
  j["violations"] = {{"clearance", s.clearance_violations}, {"separation", s.separation_violations},
                     {"speed", s.speed_violations},         {"accel", s.accel_violations},
                     {"region", s.region_violations},       {"any", s.any_violation()}};
  j["limits"] = {{"clearance_margin_m", c.clearance_margin},
                 {"separation_m", c.separation},
                 {"v_max_mps", c.v_max},
                 {"a_max_mps2", c.a_max}};
  j["path_length_m"] = r.path_length;
  j["radius_misses"] = r.radius_misses;
  j["messages"] = {{"positions_delivered", r.positions_delivered},
                   {"bitsets_delivered", r.bitsets_delivered},
                   {"bitset_words_delivered", r.bitset_words_delivered}};
  j["wall_time_s"] = info.wall_seconds;
  if (!info.setup.empty()) {
    json stages = json::array();
    double total = 0.0;
    for (const StageTime& st : info.setup) {
      stages.push_back({{"stage", st.name},
                        {"wall_s", st.wall_s},
                        {"cpu_s", st.cpu_s},
                        {"items", st.items},
                        {"counts", st.counts}});
      total += st.wall_s;
    }
    j["wall_setup"] = {
        {"stages", stages},
        {"total_wall_s", total},
        {"peak_rss_mib_after_setup", static_cast<double>(info.peak_rss_kib_setup) / 1024.0},
        {"peak_rss_mib_at_end", static_cast<double>(info.peak_rss_kib_end) / 1024.0}};
  }
  if (!info.error.empty()) j["error"] = info.error;
  return j.dump(2) + "\n";
}

void write_results(const std::filesystem::path& dir, const World& world, const MissionResult& r,
                   const RunInfo& info) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create results directory: " + ec.message());
  const int n = world.config.uav_count;

  write_atomically(dir / "summary.json", summary_json(world, r, info));

  std::ostringstream ts;
  ts << "t,completeness,H";
  for (int i = 0; i < n; ++i) {
    for (const char* q : {"p", "v", "u"}) {
      for (const char* a : {"x", "y", "z"}) ts << ',' << q << a << i;
    }
  }
  ts << '\n';
  for (const StepRecord& row : r.series) {
    ts << fmt(row.t) << ',' << fmt(row.completeness) << ',' << fmt(row.cost);
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      for (const Vec3* v : {&row.p[ui], &row.v[ui], &row.u[ui]}) {
        ts << ',' << fmt(v->x()) << ',' << fmt(v->y()) << ',' << fmt(v->z());
      }
    }
    ts << '\n';
  }
  write_atomically(dir / "timeseries.csv", ts.str());

  std::ostringstream tg;
  tg << "id,kind,x,y,z,nx,ny,nz,px,py,pz,inspected_time,inspected_by,reachable\n";
  const TargetSet& T = world.targets;
  for (std::size_t l = 0; l < T.size(); ++l) {
    const Vec3& q = T.points[l];
    const Vec3& nn = T.normals[l];
    const Vec3& pp = world.projected[l];
    tg << l << ',' << (l < T.vertex_count ? "vertex" : "centre") << ',' << fmt(q.x()) << ','
       << fmt(q.y()) << ',' << fmt(q.z()) << ',' << fmt(nn.x()) << ',' << fmt(nn.y()) << ','
       << fmt(nn.z()) << ',' << fmt(pp.x()) << ',' << fmt(pp.y()) << ',' << fmt(pp.z()) << ','
       << fmt(r.target_time[l]) << ',' << r.target_by[l] << ','
       << (world.routing ? (world.routing->reachable(l) ? 1 : 0) : -1) << '\n';
  }
  write_atomically(dir / "targets.csv", tg.str());

  std::ostringstream fc;
  fc << "facet,v0,v1,v2,centre,inspected_time\n";
  for (std::size_t f = 0; f < T.facets.size(); ++f) {
    double tmax = 0.0;
    bool done = true;
    for (int id : T.facets[f]) {
      const double tt = r.target_time[static_cast<std::size_t>(id)];
      if (tt < 0) done = false;
      tmax = std::max(tmax, tt);
    }
    const auto& fa = T.facets[f];
    fc << f << ',' << fa[0] << ',' << fa[1] << ',' << fa[2] << ',' << fa[3] << ','
       << fmt(done ? tmax : -1.0) << '\n';
  }
  write_atomically(dir / "facets.csv", fc.str());

  json cells = json::array();
  for (std::size_t i = 0; i < r.cells_t0.size(); ++i) {
    const VoronoiCell& cell = r.cells_t0[i];
    json jc;
    jc["uav"] = i;
    jc["generator"] = vec(world.starts[i]);
    jc["neighbours"] = cell.neighbours;
    jc["volume_m3"] = cell.polytope.volume();
    json verts = json::array();
    for (const Vec3& v : cell.polytope.vertices) verts.push_back(vec(v));
    jc["vertices"] = verts;
    json faces = json::array();
    for (const PolytopeFace& f : cell.polytope.faces)
      faces.push_back({{"vertices", f.vertices}, {"source", f.source}});
    jc["faces"] = faces;
    cells.push_back(jc);
  }
  write_atomically(dir / "cells_t0.json", cells.dump(1) + "\n");

  std::ostringstream off;
  off << "OFF\n" << world.mesh.vertices.size() << ' ' << world.mesh.faces.size() << " 0\n";
  for (const Vec3& v : world.mesh.vertices)
    off << fmt(v.x()) << ' ' << fmt(v.y()) << ' ' << fmt(v.z()) << '\n';
  for (const auto& f : world.mesh.faces) off << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  write_atomically(dir / "object.off", off.str());
}

}  // namespace uavinspect
