#include "uavinspect/recorder/recorder.hpp"

#include <algorithm>
#include <cmath>

#include "uavinspect/scenario/camera_rule.hpp"

namespace uavinspect {

namespace {

// Clearance and "inside" of p against the reference mesh (SafetyReport::reference).
void update_reference_safety(const SurfaceDistance& reference, const Vec3& p, double margin,
                             SafetyReport& r) {
  if (!r.reference) r.reference = SafetyReport::Reference{};
  SafetyReport::Reference& ref = *r.reference;
  const double clearance = reference.distance(p);
  const bool inside = reference.inside(p);
  if (inside) {
    ref.entered_object = true;
    ref.max_penetration = std::max(ref.max_penetration, clearance);
    ++ref.samples_inside;
  }
  const double signed_clearance = inside ? -clearance : clearance;
  ref.min_clearance = std::min(ref.min_clearance, signed_clearance);
  if (signed_clearance < margin) ++ref.clearance_violations;
}

}  // namespace

void update_safety(const Scenario& world, const std::vector<Vec3>& positions,
                   const std::vector<Vec3>& velocities, const std::vector<Vec3>& inputs,
                   SafetyReport& r) {
  const ScenarioConfig& c = world.config;
  const std::size_t n = positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = positions[i];
    const double clearance = world.surface->distance(p);
    const bool inside = world.surface->inside(p);
    if (inside) {
      r.entered_object = true;
      r.max_penetration = std::max(r.max_penetration, clearance);
    }
    const double signed_clearance = inside ? -clearance : clearance;
    r.min_clearance = std::min(r.min_clearance, signed_clearance);
    if (signed_clearance < c.clearance_margin) ++r.clearance_violations;
    if (world.reference) update_reference_safety(*world.reference, p, c.clearance_margin, r);
    const double speed = velocities[i].norm();
    r.peak_speed = std::max(r.peak_speed, speed);
    if (speed > c.v_max * (1 + 1e-9)) ++r.speed_violations;
    const double accel = inputs[i].norm();
    r.peak_accel = std::max(r.peak_accel, accel);
    if (accel > c.a_max * (1 + 1e-9)) ++r.accel_violations;
    if (!c.region.contains(p, 1e-9)) {
      r.left_region = true;
      ++r.region_violations;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const double sep = (p - positions[j]).norm();
      r.min_separation = std::min(r.min_separation, sep);
      if (sep < c.separation) ++r.separation_violations;
    }
  }
}

namespace {

// Ground-truth eq. (13) along every UAV's segment of the last step; the first contact over all
// UAVs decides the inspection time and the inspector. Returns the number of new inspections, of
// all targets and of the reachable ones (routing graph; none without one).
struct Fresh {
  std::size_t all = 0, reachable = 0;
};
Fresh inspect_truth(const Scenario& w, const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                    double t0, double dt, InspectionBits& truth, MissionResult& r) {
  Fresh fresh;
  for (std::size_t l = 0; l < w.projected.size(); ++l) {
    if (truth.inspected(l)) continue;
    double best = 2.0;
    int by = -1;
    for (std::size_t i = 0; i < from.size(); ++i) {
      const double s = first_contact(from[i], to[i], w.projected[l], w.inspection_radius);
      if (s >= 0.0 && s < best) {
        best = s;
        by = static_cast<int>(i);
      }
    }
    if (by < 0) continue;
    truth.mark(l);
    r.target_time[l] = t0 + best * dt;
    r.target_by[l] = by;
    ++fresh.all;
    if (w.routing && w.routing->reachable(l)) ++fresh.reachable;
  }
  return fresh;
}

// The camera rule's ground truth: what each UAV's camera sees at the start of step k (its
// position and pose then); UAVs in id order, so a target two cameras see is the lower id's.
Fresh inspect_truth_camera(const Scenario& w, const std::vector<Vec3>& p,
                           const std::vector<CameraPose>& poses, double t, InspectionBits& truth,
                           MissionResult& r) {
  Fresh fresh;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const int l : seen_targets(w, p[i], poses[i], truth)) {
      const auto lu = static_cast<std::size_t>(l);
      truth.mark(lu);
      r.target_time[lu] = t;
      r.target_by[lu] = static_cast<int>(i);
      ++fresh.all;
      if (w.routing && w.routing->reachable(lu)) ++fresh.reachable;
    }
  }
  return fresh;
}

}  // namespace

MissionRecorder::MissionRecorder(std::shared_ptr<const Scenario> world, MissionOptions options)
    : world_(std::move(world)), opt_(options), truth_(world_->targets.size()) {
  const ScenarioConfig& c = world_->config;
  const auto n = static_cast<std::size_t>(c.uav_count);
  r_.target_time.assign(world_->targets.size(), -1.0);
  r_.target_by.assign(world_->targets.size(), -1);
  r_.path_length.assign(n, 0.0);
  max_steps_ = static_cast<std::int64_t>(std::ceil(c.time_limit / c.dt - 1e-9));
  if (world_->routing) {
    for (std::size_t l = 0; l < world_->targets.size(); ++l) {
      if (world_->routing->reachable(l)) ++reachable_left_;
    }
  }
}

bool MissionRecorder::observe(std::int64_t k, const std::vector<Vec3>& p,
                              const std::vector<Vec3>& v, const std::vector<CameraPose>& poses) {
  const double dt = world_->config.dt;
  const double t = static_cast<double>(k) * dt;
  k_ = k;
  pos_ = p;
  vel_ = v;
  poses_ = poses;
  if (poses_.size() != p.size()) poses_.assign(p.size(), CameraPose{});
  const bool camera = world_->config.inspection_rule == InspectionRule::kCamera;
  if (k > 0 || camera) {
    const Fresh fresh = camera ? inspect_truth_camera(*world_, pos_, poses_, t, truth_, r_)
                               : inspect_truth(*world_, prev_, pos_, t - dt, dt, truth_, r_);
    if (fresh.all > 0) last_new_ = t;
    if (fresh.reachable > 0) last_new_reachable_ = t;
    reachable_left_ -= fresh.reachable;
  }
  r_.steps = k;
  r_.end_time = t;
  return truth_.complete() || k >= max_steps_;
}

void MissionRecorder::record(std::int64_t k, double cost, const std::vector<Vec3>& u,
                             const std::vector<VoronoiCell>* cells_t0) {
  if (k == 0 && cells_t0) r_.cells_t0 = *cells_t0;
  update_safety(*world_, pos_, vel_, u, r_.safety);
  if (opt_.record_series && k % std::max<std::int64_t>(1, opt_.series_stride) == 0) {
    r_.series.push_back({static_cast<double>(k) * world_->config.dt, truth_.fraction(), cost, pos_,
                         vel_, u, poses_});
  }
}

bool MissionRecorder::after_integration(const std::vector<Vec3>& p_next,
                                        const std::vector<Vec3>& v_next) {
  const ScenarioConfig& c = world_->config;
  const double t_next = static_cast<double>(k_ + 1) * c.dt;
  bool diverged = false;
  double max_speed = 0.0;
  for (std::size_t i = 0; i < p_next.size(); ++i) {
    r_.path_length[i] += (p_next[i] - pos_[i]).norm();
    max_speed = std::max(max_speed, v_next[i].norm());
    if (!p_next[i].allFinite() || !v_next[i].allFinite() ||
        (p_next[i] - c.region.center()).norm() > 2.0 * c.region.diameter()) {
      diverged = true;
    }
  }
  prev_ = pos_;
  if (diverged) {
    r_.diverged = true;
  }
  const bool quiet = opt_.stall_window > 0 && t_next - quiet_since() >= opt_.stall_window;
  const bool settled = quiet && (max_speed < opt_.stall_stop_speed || reachable_done());
  if (diverged || settled) {
    r_.steps = k_ + 1;
    r_.end_time = t_next;
    return true;
  }
  return false;
}

bool MissionRecorder::reachable_done() const {
  return world_->routing != nullptr && reachable_left_ == 0;
}

double MissionRecorder::quiet_since() const {
  // Once every reachable target is done, an unreachable one inspected now and then (from an
  // unsafe or unrouted place the law happened to pass) does not keep the run going: the window
  // counts from the last reachable inspection.
  return reachable_done() ? last_new_reachable_ : last_new_;
}

MissionResult MissionRecorder::finish() {
  // The step that ended the run (completion, stall, time limit) has no agent answer; its row
  // repeats the last inputs (they act until the end: zero-order hold).
  if (opt_.record_series && !r_.series.empty() && r_.series.back().t < r_.end_time - 1e-9) {
    StepRecord last = r_.series.back();
    last.t = r_.end_time;
    last.completeness = truth_.fraction();
    last.p = pos_;
    last.v = vel_;
    last.camera = poses_;
    r_.series.push_back(std::move(last));
  }
  if (world_->routing) {
    double last_reachable = 0.0;
    r_.reachable_targets = 0;
    r_.reachable_inspected = 0;
    for (std::size_t l = 0; l < world_->targets.size(); ++l) {
      if (!world_->routing->reachable(l)) continue;
      ++r_.reachable_targets;
      if (truth_.inspected(l)) ++r_.reachable_inspected;
      last_reachable = std::max(last_reachable, r_.target_time[l]);
    }
    r_.reachable_mission_time =
        r_.reachable_inspected == r_.reachable_targets ? last_reachable : -1.0;
  }
  r_.completeness = truth_.fraction();
  r_.complete = truth_.complete();
  r_.aborted = !aborted_.empty();
  r_.mission_time = -1.0;
  for (double tt : r_.target_time) r_.mission_time = std::max(r_.mission_time, tt);
  r_.stalled =
      !r_.complete && opt_.stall_window > 0 && r_.end_time - quiet_since() >= opt_.stall_window;
  return r_;
}

MissionResult MissionRecorder::snapshot() const {
  MissionRecorder copy(*this);
  return copy.finish();
}

}  // namespace uavinspect
