#pragma once
/// @file link.hpp The transport seam: what one agent and the world send and receive, behind a
/// small interface with two implementations, the Fast DDS one (dds/, one participant per process)
/// and the in-memory bus (memory_bus.hpp) that the in-process runner and the tests use. The
/// process logic (AgentDriver, WorldCore) sees only this interface, so an in-process run is the
/// exact reference for a distributed one and a faulty network can be simulated in process.
///
/// Delivery contract (docs/runtime.md, "Transport"): a position reaches a reader only when it
/// lies inside the box the reader set (a superset filter: readers cut to what they asked for); a
/// bitset or a position reply reaches only its recipient; states reach only their UAV's agent.
/// Samples may be late, lost, duplicated or reordered: readers must not assume otherwise.
#include <string>
#include <vector>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/geometry/box.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::runtime {

/// What reached one agent since its last receive().
struct AgentInbox {
  std::vector<StateMsg> states;           ///< its own UAV's measured states, in arrival order
  std::vector<PositionMsg> positions;     ///< peers' positions inside its box
  std::vector<BitsetMsg> bitsets;         ///< addressed to it (recipients = {its id})
  std::vector<PositionQueryMsg> queries;  ///< peers asking for positions (lock-step)
  std::vector<PositionReplyMsg> replies;  ///< answers to its own queries
  std::vector<StatusMsg> status;          ///< the world's mission status
  std::vector<int> peers_lost;            ///< peers whose transport reported them gone

  void clear();
  [[nodiscard]] bool empty() const;
};

/// One agent's end of the transport.
class AgentLink {
 public:
  virtual ~AgentLink() = default;
  virtual void send(const PositionMsg& m) = 0;
  /// One sample per recipient in m.recipients, each carrying only that recipient.
  virtual void send(const BitsetMsg& m) = 0;
  virtual void send(const PositionQueryMsg& m) = 0;
  virtual void send(const PositionReplyMsg& m) = 0;
  virtual void send(const CommandMsg& m) = 0;
  /// The agent's hello to the world (topic uavinspect/agent); after a gap it asks the world to
  /// take it back (docs/runtime.md, "Rejoin").
  virtual void send(const AgentHello& m) = 0;
  /// The positions this agent wants from now on: those inside `region` (a content filter
  /// applied by the writers; a change reaches them after some delay).
  virtual void set_position_region(const PositionRegion& region) = 0;
  /// Lock-step: returns once what was sent so far is in its readers' caches (or a bounded wait
  /// ran out), so that the command that follows cannot overtake it. Real time: no-op.
  virtual void flush() = 0;
  /// Appends what arrived since the last call to `inbox`.
  virtual void receive(AgentInbox& inbox) = 0;
};

/// An agent the transport reported gone, and why.
struct AgentLoss {
  int id = 0;
  std::string reason;
  /// A writer's liveliness lost (not its leaving): it also expires for a live agent while the
  /// world hears nobody, so the world does not count it during a shared stall.
  bool liveliness = false;
};

/// What reached the world since its last receive().
struct WorldInbox {
  std::vector<CommandMsg> commands;
  std::vector<AgentHello> hellos;
  std::vector<AgentLoss> agents_lost;  ///< agents whose transport reported them gone

  void clear();
};

/// The world simulator's end of the transport.
class WorldLink {
 public:
  virtual ~WorldLink() = default;
  virtual void send(const StateMsg& m) = 0;
  virtual void send(const StatusMsg& m) = 0;
  virtual void receive(WorldInbox& inbox) = 0;
};

}  // namespace uavinspect::runtime
