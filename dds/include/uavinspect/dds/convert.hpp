#pragma once
/// @file convert.hpp Conversions at the border between the generated wire types
/// (idl/uavinspect_msgs.idl) and the core's / runtime's plain structs. Nothing else touches the
/// generated types' fields.
#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/transport/messages.hpp"
// Generated after the core (see dds.hpp on include order).
#include "uavinspect_msgs.h"

namespace uavinspect::runtime {

msgs::PositionSample to_wire(const PositionMsg& m, std::int64_t stamp_ns);
PositionMsg from_wire(const msgs::PositionSample& s);

/// One bitset sample for `recipient`; `target_count` = |Q_T|. Precondition: the words fit
/// kMaxBitsetWords (check_runtime_limits() at start-up).
msgs::BitsetSample to_wire(const BitsetMsg& m, int recipient, std::size_t target_count,
                           std::int64_t stamp_ns);
/// The core's view of a received bitset; `recipients` holds only the sample's recipient.
BitsetMsg from_wire(const msgs::BitsetSample& s);

msgs::PositionQuery to_wire(const PositionQueryMsg& m);
PositionQueryMsg from_wire(const msgs::PositionQuery& s);
msgs::PositionReply to_wire(const PositionReplyMsg& m);
PositionReplyMsg from_wire(const msgs::PositionReply& s);

msgs::MeasuredState to_wire(const StateMsg& m);
StateMsg from_wire(const msgs::MeasuredState& s);

msgs::Command to_wire(const CommandMsg& m);
CommandMsg from_wire(const msgs::Command& s);

msgs::MissionStatus to_wire(const StatusMsg& m);
StatusMsg from_wire(const msgs::MissionStatus& s);

/// At most kMaxTruthEvents events (the caller sends the rest later).
msgs::GroundTruth to_wire(const TruthMsg& m);
TruthMsg from_wire(const msgs::GroundTruth& s);

msgs::AgentStatus to_wire(const AgentHello& m);
AgentHello from_wire(const msgs::AgentStatus& s);

}  // namespace uavinspect::runtime
