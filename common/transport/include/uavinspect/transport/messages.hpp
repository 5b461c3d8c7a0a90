#pragma once
/// @file messages.hpp DDS-free mirrors of the runtime topics that the agent component does not
/// define (idl/uavinspect_msgs.idl is the wire contract; docs/topics.md the table). The agent and
/// world cores see only these structs and the agent's PositionMsg / BitsetMsg; the Fast DDS
/// transport converts at the border (dds/include/uavinspect/dds/convert.hpp).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/paper/dynamics.hpp"

namespace uavinspect::runtime {

/// Sender id of the world simulator.
inline constexpr int kWorldSender = -1;
/// Largest team the runtime accepts (config.hpp's kMaxUavs, the IDL's MAX_UAVS).
using uavinspect::kMaxUavs;
/// Bound of the bitset's word sequence (the IDL's MAX_BITSET_WORDS): 262144 targets.
inline constexpr std::size_t kMaxBitsetWords = 4096;

/// Most balls a position region carries (the DDS filter takes at most 100 parameters: six for
/// the box, one per ball).
inline constexpr std::size_t kMaxRegionBalls = 94;

/// What a position reader lets through, applied by the writers: positions inside `box` and, when
/// `balls` is not empty, inside one of them too (the flower rule's region, docs/topics.md).
struct PositionRegion {
  PositionRegion() = default;
  PositionRegion(const Box& b) : box(b) {}  // NOLINT(google-explicit-constructor): a box alone
  Box box;
  std::vector<FilterBall> balls;
  bool empty = false;  ///< set by shrunk(): nothing is inside

  [[nodiscard]] bool contains(const Vec3& x) const {
    if (empty || !box.contains(x)) return false;
    if (balls.empty()) return true;
    return std::any_of(balls.begin(), balls.end(), [&](const FilterBall& b) {
      return (x - b.centre).squaredNorm() <= b.radius * b.radius;
    });
  }
  /// The box and every ball shrunk by d >= 0 [m]; a ball that vanishes is dropped, and when all
  /// of them do, nothing is inside (`empty`).
  [[nodiscard]] PositionRegion shrunk(double d) const {
    PositionRegion r(Box{box.lo + Vec3::Constant(d), box.hi - Vec3::Constant(d)});
    for (const FilterBall& b : balls) {
      if (b.radius > d) r.balls.push_back({b.centre, b.radius - d});
    }
    r.empty = empty || (!balls.empty() && r.balls.empty()) ||
              !(r.box.lo.array() <= r.box.hi.array()).all();
    return r;
  }
};

/// True when the two regions are the same box and the same balls in the same order.
inline bool same_region(const PositionRegion& a, const PositionRegion& b) {
  if (a.box.lo != b.box.lo || a.box.hi != b.box.hi || a.balls.size() != b.balls.size() ||
      a.empty != b.empty) {
    return false;
  }
  for (std::size_t i = 0; i < a.balls.size(); ++i) {
    if (a.balls[i].centre != b.balls[i].centre || a.balls[i].radius != b.balls[i].radius) {
      return false;
    }
  }
  return true;
}

/// Mission phases (MissionStatus::phase).
enum class Phase : std::uint8_t {
  kWaiting = 0,
  kRunning = 1,
  kComplete = 2,
  kEnded = 3,
  kAborted = 4
};
/// Agent phases (AgentStatus::phase).
enum class AgentPhase : std::uint8_t { kStarting = 0, kReady = 1, kRunning = 2, kStopping = 3 };
/// Clock modes.
enum class ClockMode : std::uint8_t { kLockstep = 0, kRealtime = 1 };

/// Topic uavinspect/state: one UAV's measured state at step `step`.
struct StateMsg {
  int uav = 0;
  std::int64_t step = 0;
  double t = 0.0;    ///< [s] simulated time
  KinematicState s;  ///< p [m], v [m/s], frame E
  /// roll, pitch, yaw [rad] of eq. (4); under eq. (6) roll and pitch are NaN and yaw is the
  /// heading the world integrates (0 unless the agent turns, i.e. under the camera rule).
  Vec3 attitude =
      Vec3(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), 0.0);
  double heading = 0.0;       ///< [rad] the camera's yaw (body x axis about +z), (-pi, pi]
  double gimbal_pitch = 0.0;  ///< [rad] the camera's pitch below the horizontal, as flown
  Vec3 omega = Vec3::Constant(
      std::numeric_limits<double>::quiet_NaN());  ///< body rates [rad/s]; NaN under eq. (6)
  std::vector<std::uint8_t> alive;                ///< alive[j] = 1: UAV j alive in the world's view
  ClockMode mode = ClockMode::kLockstep;
  /// The on-board proximity sensor: every other UAV within the world's sensing radius, with its
  /// true position and velocity at this step (dead ones too: they are still there).
  std::vector<SensedPeer> nearby;
  std::uint32_t seq = 0;  ///< the world's sample number for this UAV
  std::int64_t stamp_ns = 0;
};

/// Topic uavinspect/command: the agent's answer to the state of step `step`.
struct CommandMsg {
  int sender = 0;
  std::int64_t step = 0;
  double t = 0.0;
  Vec3 u = Vec3::Zero();      ///< [m/s^2] frame E, eq. (18)
  double yaw_rate = 0.0;      ///< [rad/s] commanded yaw rate (limited by the autopilot)
  double gimbal_pitch = 0.0;  ///< [rad] commanded camera pitch below the horizontal
  double cell_cost = 0.0;     ///< H_i of eq. (9); meaningful only when cost_sampled
  /// The agent integrated its cell this step (every step under the paper's laws, every
  /// simulation.cost_period under the goal-layer laws): false leaves H unknown for the step.
  bool cost_sampled = true;
  double cell_volume = 0.0;  ///< [m^3]
  bool radius_sufficient = true;
  std::uint32_t positions_used = 0, bitsets_used = 0, bitset_words_used = 0;
  std::uint32_t voronoi_degree = 0;  ///< |N_i|: the cell's neighbours this step
  std::uint32_t seq = 0;             ///< the agent's command number
  /// Message problems of the agent so far (lost writes, acknowledgement and query timeouts,
  /// unverified steps, certain-box misses, late samples), for observers; the mission does not
  /// read it.
  std::uint32_t problems = 0;
  std::int64_t stamp_ns = 0;
};

/// Topic uavinspect/position_query: `sender` asks every live peer for its position of `step`
/// (lock-step, when the box certainly in force at the writers did not cover its request).
struct PositionQueryMsg {
  int sender = 0;          ///< the requester
  std::int64_t step = -1;  ///< step of the positions asked for (-1: the announcements)
  PositionFilter filter;   ///< the requester's AgentCore::filter(): centre +- half_width [m]
  std::int64_t stamp_ns = 0;
};

/// Topic uavinspect/position_reply: `sender`'s answer to `recipient`'s query. The position
/// travels only when it passes the query's filter; otherwise only inside = false does.
struct PositionReplyMsg {
  int sender = 0;     ///< the responder
  int recipient = 0;  ///< the requester
  std::int64_t step = -1;
  bool inside = false;
  PositionMsg position;  ///< meaningful only when inside (sender, step, t, p)
  std::int64_t stamp_ns = 0;
};

/// Topic uavinspect/status.
struct StatusMsg {
  Phase phase = Phase::kWaiting;
  std::int64_t step = 0;
  double t = 0.0;
  double completeness = 0.0;
  std::uint32_t inspected = 0, target_count = 0, uav_count = 0;
  std::vector<std::uint8_t> alive;
  double wall_elapsed = 0.0;  ///< [s]
  std::string message;
  std::int64_t stamp_ns = 0;
};

/// One first inspection (ground truth): target id, the UAV, the simulated time [s].
struct InspectionEvent {
  std::uint32_t target = 0;
  int uav = -1;
  double t = 0.0;
};
/// Bound of TruthMsg::events per sample (the IDL's MAX_TRUTH_EVENTS).
inline constexpr std::size_t kMaxTruthEvents = 2048;

/// Topic uavinspect/truth: the world's ground truth for observers (the live view).
struct TruthMsg {
  std::uint64_t seq = 0;  ///< 0, 1, 2, ... per sample
  std::int64_t step = 0;
  double t = 0.0;                                          ///< [s]
  double completeness = 0.0;                               ///< 0..1
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< H of eq. (9), last recorded step
  std::uint32_t inspected = 0, target_count = 0;
  std::vector<Vec3> p;  ///< [m] true positions, by UAV id
  std::vector<std::uint8_t> alive;
  std::vector<std::uint32_t> problems;  ///< per UAV, from its newest command
  std::uint32_t first_event = 0;        ///< index of events[0] among the run's first inspections
  std::vector<InspectionEvent> events;  ///< first inspections not sent before, by time
  double wall_elapsed = 0.0;            ///< [s]
  std::int64_t stamp_ns = 0;
};

/// Topic uavinspect/agent.
struct AgentHello {
  int sender = 0;
  AgentPhase phase = AgentPhase::kStarting;
  int pid = 0;
  std::string host;
  std::int64_t start_ns = 0;
  std::uint32_t peers_matched = 0;
  std::int64_t stamp_ns = 0;
};

}  // namespace uavinspect::runtime
