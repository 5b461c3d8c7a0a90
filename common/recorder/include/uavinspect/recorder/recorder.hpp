#pragma once
/// @file recorder.hpp The world side of a mission that every runner shares (the world core of the
/// simulator process, and so the in-process runner too): ground truth (inspection from true
/// positions, clearance, separation, limits), the stop rules, and the MissionResult. Evaluated
/// independently of what the agents believe.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/paper/inspection.hpp"

namespace uavinspect {

struct MissionOptions {
  /// Stop early when nothing new was inspected for this long and every UAV is slower than
  /// stall_stop_speed (the law has settled), or every reachable target (a safe viewpoint in the
  /// routing graph, goal-seeking laws only) is inspected and no reachable one was newly
  /// inspected for this long (an unreachable target inspected now and then does not reset the
  /// window then). 0 disables.
  double stall_window = 30.0;      ///< [s]
  double stall_stop_speed = 0.05;  ///< [m/s]
  bool record_series = true;       ///< one row per step in MissionResult::series
  std::int64_t series_stride = 1;  ///< keep every n-th step
};

struct StepRecord {
  double t = 0.0;
  double completeness = 0.0;  ///< ground truth, fraction of targets
  double cost = 0.0;          ///< H of eq. (9) for the partition the agents used this step
  std::vector<Vec3> p, v, u;
  std::vector<CameraPose> camera;  ///< per UAV: heading and gimbal pitch [rad]
};

/// Worst safety figures over a run, and whether each configured limit was violated.
struct SafetyReport {
  double min_clearance = 1e300;   ///< [m] to the object's surface, over all steps and UAVs
  double min_separation = 1e300;  ///< [m] between two UAVs
  double peak_speed = 0.0;        ///< [m/s]
  double peak_accel = 0.0;        ///< [m/s^2] |u|
  bool entered_object = false;    ///< any UAV inside W at any step
  double max_penetration = 0.0;   ///< [m] deepest point inside W
  bool left_region = false;       ///< any UAV outside Q
  std::int64_t clearance_violations = 0, separation_violations = 0, speed_violations = 0,
               accel_violations = 0, region_violations = 0;  ///< counts of (step, UAV) samples
  /// The same against object.reference_mesh (the truth a scan was taken of), when there is one:
  /// what a reconstruction error would have cost. Not counted in any_violation().
  struct Reference {
    double min_clearance = 1e300;  ///< [m], negative inside
    bool entered_object = false;
    double max_penetration = 0.0;           ///< [m]
    std::int64_t clearance_violations = 0;  ///< (step, UAV) samples closer than the margin
    std::int64_t samples_inside = 0;        ///< (step, UAV) samples inside it
  };
  std::optional<Reference> reference;
  [[nodiscard]] bool any_violation() const {
    return clearance_violations + separation_violations + speed_violations + accel_violations +
               region_violations >
           0;
  }
};

/// How local the position exchange was, per UAV, summed over the steps it answered: the positions
/// its core was given against the Voronoi degree |N_i| of the cell it built (issue 14: "only with
/// Voronoi neighbours"). summary.json "messages" gives the means per step.
struct MessageLocality {
  std::vector<std::int64_t> answered_steps;
  std::vector<std::int64_t> positions_used;
  std::vector<std::int64_t> voronoi_degree;
};

struct MissionResult {
  std::int64_t steps = 0;
  double end_time = 0.0;       ///< [s] simulated time when the run stopped
  bool complete = false;       ///< every target inspected (ground truth)
  double completeness = 0.0;   ///< fraction at the end
  double mission_time = -1.0;  ///< [s] time of the last new inspection (t_f); -1 when none
  bool stalled = false;        ///< incomplete, and nothing new inspected in the last stall_window
  /// Targets with a safe viewpoint in the routing graph (Scenario::routing); -1 when the law builds
  /// none (paper laws). The rest cannot be inspected without breaking clearance or leaving Q.
  std::int64_t reachable_targets = -1;
  std::int64_t reachable_inspected = 0;  ///< of those, inspected at the end (ground truth)
  /// [s] when the last reachable target was first inspected (every reachable one was); -1
  /// otherwise. mission_time can be later: a UAV may pass within reach of an "unreachable"
  /// target's projection by chance after the reachable ones are done.
  double reachable_mission_time = -1.0;
  bool diverged = false;            ///< a state became non-finite or left Q by more than |Q|
  bool aborted = false;             ///< stopped for an outside reason (MissionRecorder::abort)
  std::vector<double> target_time;  ///< [s] ground-truth first inspection time; -1 never
  std::vector<int> target_by;       ///< UAV that first inspected it; -1 never
  std::vector<double> path_length;  ///< [m] per UAV
  std::vector<VoronoiCell> cells_t0;
  std::vector<StepRecord> series;
  SafetyReport safety;
  std::int64_t radius_misses = 0;  ///< agent steps whose filter did not cover the needed radius
  std::int64_t positions_delivered = 0, bitsets_delivered = 0, bitset_words_delivered = 0;
  MessageLocality locality;
};

/// The world side of a mission, shared by every runner (the in-process one and the world
/// simulator process) so that they inspect, record, judge safety and stop identically:
///   observe(k, p, v, poses) at the start of step k with the true state (inspects the segments
///                     flown since step k-1, or under the camera rule what each camera sees
///                     now; returns true when the mission must stop now);
///   record(k, cost, u) after the agents answered step k;
///   after_integration(p_next, v_next) once the world integrated step k (returns true to stop:
///                     divergence or a settled stall);
///   finish()          the MissionResult.
class MissionRecorder {
 public:
  MissionRecorder(std::shared_ptr<const Scenario> world, MissionOptions options);
  bool observe(std::int64_t k, const std::vector<Vec3>& p, const std::vector<Vec3>& v,
               const std::vector<CameraPose>& poses = {});
  void record(std::int64_t k, double cost, const std::vector<Vec3>& u,
              const std::vector<VoronoiCell>* cells_t0 = nullptr);
  bool after_integration(const std::vector<Vec3>& p_next, const std::vector<Vec3>& v_next);
  /// Marks that the run stopped for an outside reason (e.g. every agent dead).
  void abort(const std::string& reason) { aborted_ = reason; }
  [[nodiscard]] const InspectionBits& truth() const { return truth_; }
  [[nodiscard]] const MissionResult& partial() const { return r_; }
  [[nodiscard]] std::int64_t max_steps() const { return max_steps_; }
  [[nodiscard]] const std::string& abort_reason() const { return aborted_; }
  MissionResult finish();
  /// What finish() would return now, leaving the recorder as it is (partial results).
  [[nodiscard]] MissionResult snapshot() const;
  MissionResult& result() { return r_; }
  /// Every reachable target inspected (false without a routing graph).
  [[nodiscard]] bool reachable_done() const;
  /// Where the stall window counts from: the last new inspection, or the last new reachable one
  /// once every reachable target is done.
  [[nodiscard]] double quiet_since() const;

 private:
  std::shared_ptr<const Scenario> world_;
  MissionOptions opt_;
  MissionResult r_;
  InspectionBits truth_;
  std::vector<Vec3> prev_, pos_, vel_;
  std::vector<CameraPose> poses_;
  std::int64_t k_ = 0, max_steps_ = 0;
  double last_new_ = 0.0;
  double last_new_reachable_ = 0.0;
  std::size_t reachable_left_ = 0;  ///< reachable targets not inspected yet
  std::string aborted_;
};

/// Ground-truth safety bookkeeping for one step, shared by every runner (the in-process one and
/// the world simulator). `positions`, `velocities` and `inputs` are per UAV.
void update_safety(const Scenario& world, const std::vector<Vec3>& positions,
                   const std::vector<Vec3>& velocities, const std::vector<Vec3>& inputs,
                   SafetyReport& report);

}  // namespace uavinspect
