#include "uavinspect/world_core/world_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "uavinspect/config/config.hpp"
#include "uavinspect/planning/velocity_filter.hpp"
#include "uavinspect/transport/team_timeouts.hpp"

namespace uavinspect::worldsim {

namespace {
constexpr double kRadPerDegree = 3.14159265358979323846 / 180.0;
}  // namespace

WorldCore::WorldCore(std::shared_ptr<const Scenario> world, WorldOptions options)
    : world_(std::move(world)), opt_(std::move(options)), rec_(world_, opt_.mission) {
  const auto n = static_cast<std::size_t>(world_->config.uav_count);
  di_.resize(n);
  for (std::size_t i = 0; i < n; ++i) di_[i].p = world_->starts[i];
  if (opt_.dynamics == Dynamics::kQuadrotor) {
    validate(opt_.quadrotor, "quadrotor");
    for (std::size_t i = 0; i < n; ++i) quad_.emplace_back(opt_.quadrotor, world_->starts[i]);
  }
  yaw_.assign(n, 0.0);
  gimbal_.assign(n, 0.0);
  cmd_.resize(n);
  alive_.assign(n, 1);
  hold_.assign(n, 0);
  autopilot_.resize(n);
  state_seq_.assign(n, 0);
  last_command_.assign(n, -1);
  locality_.answered_steps.assign(n, 0);
  locality_.positions_used.assign(n, 0);
  locality_.voronoi_degree.assign(n, 0);
  using Clamp = AutopilotOptions::Clamp;
  clamp_ = opt_.autopilot.clamp == Clamp::kOn ||
           (opt_.autopilot.clamp == Clamp::kAuto && uses_goal_layer(world_->config.law));
  if (opt_.autopilot.command_validity_steps < 0) {
    throw InputError("--command-validity: value '" +
                     std::to_string(opt_.autopilot.command_validity_steps) +
                     "': expected an integer >= 0 [steps]");
  }
  if (!(opt_.sensing_radius >= 0.0) || !std::isfinite(opt_.sensing_radius)) {
    throw InputError("--sensing-radius: value '" + std::to_string(opt_.sensing_radius) +
                     "': expected a finite number >= 0 [m]");
  }
  problems_.assign(n, 0);
  truth_queued_.assign(world_->targets.size(), 0);
  // The cells of step 0: every agent builds its first cell from all announcements (its filter
  // starts as all of Q), which is this exact call (generators sorted by id).
  cells_t0_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Generator> others;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) others.push_back({static_cast<int>(j), world_->starts[j]});
    }
    cells_t0_[i] =
        voronoi_cell(world_->config.region, world_->starts[i], static_cast<int>(i), others);
  }
}

KinematicState WorldCore::kinematic(std::size_t i) const {
  return quad_.empty() ? di_[i] : quad_[i].kinematic();
}

CameraPose WorldCore::camera(std::size_t i) const {
  const double yaw = quad_.empty() ? angle_difference(yaw_[i], 0.0) : heading(quad_[i].state().R);
  return {yaw, gimbal_[i]};
}

int WorldCore::alive_count() const {
  return static_cast<int>(std::count(alive_.begin(), alive_.end(), std::uint8_t{1}));
}

double WorldCore::peak_tilt() const {
  double m = 0.0;
  for (const Quadrotor& q : quad_) m = std::max(m, q.peak_tilt());
  return m;
}

bool WorldCore::begin_step() {
  const std::size_t n = alive_.size();
  for (const int uav : readmit_) {
    const auto i = static_cast<std::size_t>(uav);
    if (alive_[i]) continue;
    alive_[i] = 1;
    cmd_[i].reset();
    hold_[i] = 0;
    rejoins_.push_back({uav, k_, time()});
  }
  readmit_.clear();
  std::vector<Vec3> p(n), v(n);
  std::vector<CameraPose> poses(n);
  for (std::size_t i = 0; i < n; ++i) {
    const KinematicState s = kinematic(i);
    p[i] = s.p;
    v[i] = s.v;
    poses[i] = camera(i);
  }
  begun_ = true;
  if (rec_.observe(k_, p, v, poses)) return true;
  if (alive_count() == 0) {
    rec_.abort("every agent is dead");
    return true;
  }
  return false;
}

std::vector<runtime::StateMsg> WorldCore::states() {
  std::vector<runtime::StateMsg> out;
  for (std::size_t i = 0; i < alive_.size(); ++i) {
    if (!alive_[i]) continue;
    runtime::StateMsg m;
    m.uav = static_cast<int>(i);
    m.step = k_;
    m.t = time();
    m.s = kinematic(i);
    const CameraPose pose = camera(i);
    m.heading = pose.yaw;
    m.gimbal_pitch = pose.pitch;
    m.attitude.z() = pose.yaw;
    if (!quad_.empty()) {
      m.attitude = euler_from_rotation(quad_[i].state().R);
      m.omega = quad_[i].state().omega;
    }
    m.alive = alive_;
    m.mode = opt_.mode;
    m.seq = ++state_seq_[i];
    if (opt_.sensing_radius > 0.0) {
      for (std::size_t j = 0; j < alive_.size(); ++j) {
        if (j == i) continue;
        const KinematicState o = kinematic(j);
        if ((o.p - m.s.p).norm() > opt_.sensing_radius) continue;
        m.nearby.push_back({static_cast<int>(j), m.t, o.p, o.v, alive_[j] != 0});
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

void WorldCore::on_command(const runtime::CommandMsg& c) {
  if (c.sender < 0 || c.sender >= static_cast<int>(alive_.size())) return;
  const auto i = static_cast<std::size_t>(c.sender);
  command_in_[c.sender].on(c.seq, command_links_[c.sender]);
  if (!alive_[i]) return;
  last_command_[i] = std::max(last_command_[i], c.step);
  // The autopilot never flies a command it cannot read: NaN or infinite fields are rejected.
  // In lock-step such an answer still answers the step (the UAV holds for it), so one bad
  // message does not stop the clock.
  const bool finite = c.u.allFinite() && std::isfinite(c.cell_cost) &&
                      std::isfinite(c.cell_volume) && std::isfinite(c.yaw_rate) &&
                      std::isfinite(c.gimbal_pitch);
  if (!finite) ++autopilot_[i].rejected;
  problems_[i] = std::max(problems_[i], c.problems);
  if (opt_.mode == runtime::ClockMode::kLockstep) {
    if (c.step != k_) return;
    cmd_[i] = c;
    hold_[i] = finite ? 0 : 1;
    if (!finite) {
      cmd_[i]->u = Vec3::Zero();
      cmd_[i]->cell_cost = 0.0;
      cmd_[i]->yaw_rate = 0.0;
      cmd_[i]->gimbal_pitch = gimbal_[i];
    }
  } else if (finite && c.step <= k_ && (!cmd_[i] || c.step > cmd_[i]->step)) {
    cmd_[i] = c;
  }
}

bool WorldCore::all_answered() const { return unanswered().empty(); }

std::vector<int> WorldCore::unanswered() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < alive_.size(); ++i) {
    if (alive_[i] && (!cmd_[i] || cmd_[i]->step != k_)) out.push_back(static_cast<int>(i));
  }
  return out;
}

void WorldCore::declare_dead(int uav, const std::string& reason) {
  if (uav < 0 || uav >= static_cast<int>(alive_.size())) return;
  const auto i = static_cast<std::size_t>(uav);
  if (!alive_[i]) return;
  alive_[i] = 0;
  cmd_[i].reset();
  hold_[i] = 0;
  deaths_.push_back({uav, k_, time(), reason});
}

void WorldCore::readmit(int uav) {
  if (uav < 0 || uav >= static_cast<int>(alive_.size())) return;
  if (alive_[static_cast<std::size_t>(uav)]) return;
  if (std::find(readmit_.begin(), readmit_.end(), uav) == readmit_.end()) readmit_.push_back(uav);
}

namespace {

/// The failsafe hold: brake at up to a_max until at rest, then hover (u = 0).
Vec3 brake(const Vec3& v, double dt, double a_max) {
  if (v.squaredNorm() == 0.0) return Vec3::Zero();
  const Vec3 b = -v / dt;
  return b.norm() > a_max ? Vec3(b.normalized() * a_max) : b;
}

}  // namespace

Vec3 WorldCore::applied(std::size_t i, double& cost, bool& cost_known, double& yaw_rate) {
  const ScenarioConfig& c = world_->config;
  AutopilotCounters& ap = autopilot_[i];
  const Vec3 v = kinematic(i).v;
  yaw_rate = 0.0;  // the hold keeps the heading
  if (!alive_[i]) {
    ++ap.failsafe_steps;
    return brake(v, c.dt, c.a_max);
  }
  if (!cmd_[i]) return Vec3::Zero();  // real time before the first command: at rest
  const runtime::CommandMsg& m = *cmd_[i];
  if (m.step == k_) {  // count each answer once (real time holds old ones)
    if (!m.radius_sufficient) ++radius_misses_;
    bitsets_ += m.bitsets_used;
    words_ += m.bitset_words_used;
    ++locality_.answered_steps[i];
    locality_.positions_used[i] += m.positions_used;
    locality_.voronoi_degree[i] += m.voronoi_degree;
  }
  if (hold_[i]) {
    ++ap.failsafe_steps;
    return brake(v, c.dt, c.a_max);
  }
  if (m.step < k_) {
    if (k_ - m.step > opt_.autopilot.command_validity_steps) {
      ++ap.stale_steps;
      ++ap.failsafe_steps;
      return brake(v, c.dt, c.a_max);
    }
    ++ap.held_steps;
  }
  if (m.cost_sampled) {
    cost += m.cell_cost;
  } else {
    cost_known = false;
  }
  // The camera: the yaw rate within the autopilot's limit, the gimbal within its range.
  yaw_rate = limit_yaw_rate(m.yaw_rate, c.yaw_rate_max_deg * kRadPerDegree);
  gimbal_[i] = std::clamp(m.gimbal_pitch, c.camera.gimbal_pitch_min_deg * kRadPerDegree,
                          c.camera.gimbal_pitch_max_deg * kRadPerDegree);
  Vec3 u = m.u;
  // 1e-9 relative: a law that keeps |u| <= a_max rounds to a few ulps above it, never more.
  bool clamped = false;
  if (clamp_ && u.norm() > c.a_max * (1.0 + 1e-9)) {
    u *= c.a_max / u.norm();
    ++ap.clamped;
    clamped = true;
  }
  // A held command was computed for an earlier state, a clamped one is not what a law within the
  // limits sends (forged, or a faulty agent): flown, neither may take the speed past v_max (the
  // law limited it for the velocity it saw, not for this one; an autopilot keeps its envelope).
  if (clamp_ && (m.step < k_ || clamped)) u = limit_command(u, v, c.v_max, c.a_max, c.dt);
  return u;
}

bool WorldCore::end_step() {
  const ScenarioConfig& c = world_->config;
  const std::size_t n = alive_.size();
  std::vector<Vec3> u(n, Vec3::Zero());
  std::vector<double> yaw_rate(n, 0.0);
  double cost = 0.0;
  bool cost_known = true;
  for (std::size_t i = 0; i < n; ++i) u[i] = applied(i, cost, cost_known, yaw_rate[i]);
  // H of eq. (9) is known when every flown command carries its cell's term (not-a-number else).
  if (cost_known) last_cost_ = cost;
  rec_.record(k_, cost_known ? cost : std::numeric_limits<double>::quiet_NaN(), u, &cells_t0_);
  std::vector<Vec3> p(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (quad_.empty()) {
      di_[i] = step_double_integrator(di_[i], u[i], c.dt);  // eq. (6), zero-order hold
      yaw_[i] += c.dt * yaw_rate[i];                        // the heading (not the paper's)
    } else {
      quad_[i].step(u[i], c.dt, yaw_rate[i]);  // eqs. (1)-(5), zero-order hold of u
    }
    const KinematicState s = kinematic(i);
    p[i] = s.p;
    v[i] = s.v;
  }
  if (opt_.mode == runtime::ClockMode::kLockstep) {
    for (auto& m : cmd_) m.reset();
    std::fill(hold_.begin(), hold_.end(), 0);
  }
  const bool stop = rec_.after_integration(p, v);
  ++k_;
  return stop;
}

MissionResult WorldCore::finish() { return with_counters(rec_.finish()); }

MissionResult WorldCore::snapshot() const { return with_counters(rec_.snapshot()); }

MissionResult WorldCore::with_counters(MissionResult r) const {
  r.radius_misses = radius_misses_;
  // Every position a core was given: the sum over the UAVs of what MessageLocality counts.
  r.positions_delivered = std::accumulate(locality_.positions_used.begin(),
                                          locality_.positions_used.end(), std::int64_t{0});
  r.bitsets_delivered = bitsets_;
  r.bitset_words_delivered = words_;
  r.locality = locality_;
  return r;
}

runtime::StatusMsg WorldCore::status(runtime::Phase phase, const std::string& message) const {
  runtime::StatusMsg s;
  s.phase = phase;
  s.step = k_;
  s.t = time();
  s.completeness = rec_.truth().fraction();
  s.inspected = static_cast<std::uint32_t>(rec_.truth().count());
  s.target_count = static_cast<std::uint32_t>(world_->targets.size());
  s.uav_count = static_cast<std::uint32_t>(alive_.size());
  s.alive = alive_;
  s.message = message;
  return s;
}

runtime::TruthMsg WorldCore::take_truth() {
  const MissionResult& r = rec_.partial();
  runtime::TruthMsg m;
  m.seq = truth_seq_++;
  m.step = k_;
  m.t = time();
  m.completeness = rec_.truth().fraction();
  if (!r.series.empty()) m.cost = last_cost_;
  m.inspected = static_cast<std::uint32_t>(rec_.truth().count());
  m.target_count = static_cast<std::uint32_t>(world_->targets.size());
  for (std::size_t i = 0; i < alive_.size(); ++i) m.p.push_back(kinematic(i).p);
  m.alive = alive_;
  m.problems = problems_;
  // Queue the targets first inspected since the last call, earliest first.
  if (rec_.truth().count() != truth_seen_) {
    truth_seen_ = rec_.truth().count();
    std::vector<runtime::InspectionEvent> fresh;
    for (std::size_t l = 0; l < r.target_time.size(); ++l) {
      if (r.target_time[l] < 0 || truth_queued_[l]) continue;
      truth_queued_[l] = 1;
      fresh.push_back({static_cast<std::uint32_t>(l), r.target_by[l], r.target_time[l]});
    }
    std::stable_sort(fresh.begin(), fresh.end(),
                     [](const auto& a, const auto& b) { return a.t < b.t; });
    truth_queue_.insert(truth_queue_.end(), fresh.begin(), fresh.end());
  }
  const std::size_t take = std::min(truth_queue_.size(), runtime::kMaxTruthEvents);
  m.first_event = truth_taken_;
  m.events.assign(truth_queue_.begin(), truth_queue_.begin() + static_cast<std::ptrdiff_t>(take));
  truth_queue_.erase(truth_queue_.begin(),
                     truth_queue_.begin() + static_cast<std::ptrdiff_t>(take));
  truth_taken_ += static_cast<std::uint32_t>(take);
  return m;
}

bool WorldCore::truth_pending() const {
  return !truth_queue_.empty() || rec_.truth().count() != truth_seen_;
}

double default_heartbeat_timeout(int agents) { return runtime::team_silence_timeout(agents); }

SilenceVerdict silent_agents(const std::map<int, double>& age, const SilenceRule& rule,
                             double since_stall, const std::map<int, double>& since_together) {
  double youngest = std::numeric_limits<double>::infinity();
  for (const auto& [id, a] : age) youngest = std::min(youngest, a);
  SilenceVerdict v;
  v.stalled = age.size() >= 2 && youngest > rule.stall_window;
  const bool settling = v.stalled || since_stall < rule.stall_window;
  v.limit = settling ? rule.stalled_timeout : rule.timeout;
  // Silent agents in increasing age; neighbours in that order closer than `together` form a
  // group (single linkage: a chain of close silences is one cause).
  std::vector<std::pair<double, int>> silent;
  for (const auto& [id, a] : age) {
    if (a > rule.stall_window) silent.emplace_back(a, id);
  }
  std::sort(silent.begin(), silent.end());
  for (std::size_t k = 0; k < silent.size(); ++k) {
    const bool near_prev = k > 0 && silent[k].first - silent[k - 1].first <= rule.together;
    const bool near_next =
        k + 1 < silent.size() && silent[k + 1].first - silent[k].first <= rule.together;
    if (near_prev || near_next) v.together.push_back(silent[k].second);
  }
  std::sort(v.together.begin(), v.together.end());
  for (const auto& [id, a] : age) {
    const auto was = since_together.find(id);
    const bool grouped = std::binary_search(v.together.begin(), v.together.end(), id) ||
                         (was != since_together.end() && was->second < rule.stall_window);
    const double limit = grouped ? rule.stalled_timeout : v.limit;
    if (a > limit) {
      v.dead.push_back(id);
      v.dead_limit.push_back(limit);
    }
  }
  return v;
}

std::optional<ExitReport> parse_exit_report(const std::string& line, std::string* error) {
  const std::string expected =
      "expected \"exited <agent id 0.." + std::to_string(kMaxUavs - 1) + "> <how it exited>\"";
  const std::string head = "exited ";
  if (line.rfind(head, 0) != 0) {
    if (error) *error = expected;
    return std::nullopt;
  }
  std::size_t k = head.size();
  const std::size_t digits = k;
  int uav = 0;
  while (k < line.size() && line[k] >= '0' && line[k] <= '9' && k - digits < 4) {
    uav = 10 * uav + (line[k] - '0');
    ++k;
  }
  if (k == digits || k >= line.size() || line[k] != ' ' || uav >= kMaxUavs ||
      k + 1 >= line.size()) {
    if (error) *error = expected;
    return std::nullopt;
  }
  return ExitReport{uav, line.substr(k + 1)};
}

}  // namespace uavinspect::worldsim
