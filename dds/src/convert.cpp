#include "uavinspect/dds/convert.hpp"

#include <limits>

namespace uavinspect::runtime {

msgs::PositionSample to_wire(const PositionMsg& m, std::int64_t stamp_ns) {
  msgs::PositionSample s;
  s.sender(m.sender);
  s.step(m.step);
  s.t(m.t);
  s.px(m.position.x());
  s.py(m.position.y());
  s.pz(m.position.z());
  s.seq(m.seq);
  s.stamp_ns(stamp_ns);
  return s;
}

PositionMsg from_wire(const msgs::PositionSample& s) {
  return PositionMsg{s.sender(), s.step(), s.t(), Vec3(s.px(), s.py(), s.pz()), s.seq()};
}

msgs::BitsetSample to_wire(const BitsetMsg& m, int recipient, std::size_t target_count,
                           std::int64_t stamp_ns) {
  msgs::BitsetSample s;
  s.sender(m.sender);
  s.recipient(recipient);
  s.step(m.step);
  s.t(m.t);
  s.target_count(static_cast<std::uint32_t>(target_count));
  s.count(m.count);
  s.version(m.version);
  s.words(m.words);
  s.seq(m.seq);
  s.stamp_ns(stamp_ns);
  return s;
}

BitsetMsg from_wire(const msgs::BitsetSample& s) {
  BitsetMsg m;
  m.sender = s.sender();
  m.step = s.step();
  m.t = s.t();
  m.words = s.words();
  m.count = s.count();
  m.version = s.version();
  m.recipients = {s.recipient()};
  m.seq = s.seq();
  return m;
}

msgs::PositionQuery to_wire(const PositionQueryMsg& m) {
  msgs::PositionQuery s;
  s.sender(m.sender);
  s.step(m.step);
  s.cx(m.filter.centre.x());
  s.cy(m.filter.centre.y());
  s.cz(m.filter.centre.z());
  s.half_width(m.filter.half_width);
  s.stamp_ns(m.stamp_ns);
  return s;
}

PositionQueryMsg from_wire(const msgs::PositionQuery& s) {
  PositionQueryMsg m;
  m.sender = s.sender();
  m.step = s.step();
  m.filter.centre = Vec3(s.cx(), s.cy(), s.cz());
  m.filter.half_width = s.half_width();
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::PositionReply to_wire(const PositionReplyMsg& m) {
  msgs::PositionReply s;
  s.sender(m.sender);
  s.recipient(m.recipient);
  s.step(m.step);
  s.inside(m.inside);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.t(m.inside ? m.position.t : nan);
  s.px(m.inside ? m.position.position.x() : nan);
  s.py(m.inside ? m.position.position.y() : nan);
  s.pz(m.inside ? m.position.position.z() : nan);
  s.stamp_ns(m.stamp_ns);
  return s;
}

PositionReplyMsg from_wire(const msgs::PositionReply& s) {
  PositionReplyMsg m;
  m.sender = s.sender();
  m.recipient = s.recipient();
  m.step = s.step();
  m.inside = s.inside();
  m.position = PositionMsg{s.sender(), s.step(), s.t(), Vec3(s.px(), s.py(), s.pz())};
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::MeasuredState to_wire(const StateMsg& m) {
  msgs::MeasuredState s;
  s.uav(m.uav);
  s.sender(kWorldSender);
  s.step(m.step);
  s.t(m.t);
  s.px(m.s.p.x());
  s.py(m.s.p.y());
  s.pz(m.s.p.z());
  s.vx(m.s.v.x());
  s.vy(m.s.v.y());
  s.vz(m.s.v.z());
  s.roll(m.attitude.x());
  s.pitch(m.attitude.y());
  s.yaw(m.attitude.z());
  s.wx(m.omega.x());
  s.wy(m.omega.y());
  s.wz(m.omega.z());
  s.heading(m.heading);
  s.gimbal_pitch(m.gimbal_pitch);
  s.alive(m.alive);
  s.clock_mode(static_cast<std::uint8_t>(m.mode));
  std::vector<msgs::SensedUav> nearby;
  for (const SensedPeer& p : m.nearby) {
    msgs::SensedUav u;
    u.uav(p.id);
    u.px(p.p.x());
    u.py(p.p.y());
    u.pz(p.p.z());
    u.vx(p.v.x());
    u.vy(p.v.y());
    u.vz(p.v.z());
    u.alive(p.cooperates);
    nearby.push_back(u);
  }
  s.nearby(std::move(nearby));
  s.seq(m.seq);
  s.stamp_ns(m.stamp_ns);
  return s;
}

StateMsg from_wire(const msgs::MeasuredState& s) {
  StateMsg m;
  m.uav = s.uav();
  m.step = s.step();
  m.t = s.t();
  m.s.p = Vec3(s.px(), s.py(), s.pz());
  m.s.v = Vec3(s.vx(), s.vy(), s.vz());
  m.attitude = Vec3(s.roll(), s.pitch(), s.yaw());
  m.omega = Vec3(s.wx(), s.wy(), s.wz());
  m.heading = s.heading();
  m.gimbal_pitch = s.gimbal_pitch();
  m.alive = s.alive();
  m.mode = s.clock_mode() == 1 ? ClockMode::kRealtime : ClockMode::kLockstep;
  for (const msgs::SensedUav& u : s.nearby()) {
    m.nearby.push_back(
        {u.uav(), m.t, Vec3(u.px(), u.py(), u.pz()), Vec3(u.vx(), u.vy(), u.vz()), u.alive()});
  }
  m.seq = s.seq();
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::Command to_wire(const CommandMsg& m) {
  msgs::Command s;
  s.sender(m.sender);
  s.step(m.step);
  s.t(m.t);
  s.ux(m.u.x());
  s.uy(m.u.y());
  s.uz(m.u.z());
  s.yaw_rate(m.yaw_rate);
  s.gimbal_pitch(m.gimbal_pitch);
  s.cell_cost(m.cell_cost);
  s.cost_sampled(m.cost_sampled);
  s.cell_volume(m.cell_volume);
  s.radius_sufficient(m.radius_sufficient);
  s.positions_used(m.positions_used);
  s.bitsets_used(m.bitsets_used);
  s.bitset_words_used(m.bitset_words_used);
  s.voronoi_degree(m.voronoi_degree);
  s.seq(m.seq);
  s.problems(m.problems);
  s.stamp_ns(m.stamp_ns);
  return s;
}

CommandMsg from_wire(const msgs::Command& s) {
  CommandMsg m;
  m.sender = s.sender();
  m.step = s.step();
  m.t = s.t();
  m.u = Vec3(s.ux(), s.uy(), s.uz());
  m.yaw_rate = s.yaw_rate();
  m.gimbal_pitch = s.gimbal_pitch();
  m.cell_cost = s.cell_cost();
  m.cost_sampled = s.cost_sampled();
  m.cell_volume = s.cell_volume();
  m.radius_sufficient = s.radius_sufficient();
  m.positions_used = s.positions_used();
  m.bitsets_used = s.bitsets_used();
  m.bitset_words_used = s.bitset_words_used();
  m.voronoi_degree = s.voronoi_degree();
  m.seq = s.seq();
  m.problems = s.problems();
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::MissionStatus to_wire(const StatusMsg& m) {
  msgs::MissionStatus s;
  s.sender(kWorldSender);
  s.phase(static_cast<std::uint8_t>(m.phase));
  s.step(m.step);
  s.t(m.t);
  s.completeness(m.completeness);
  s.inspected(m.inspected);
  s.target_count(m.target_count);
  s.uav_count(m.uav_count);
  s.alive(m.alive);
  s.wall_elapsed(m.wall_elapsed);
  s.message(m.message.substr(0, 200));
  s.stamp_ns(m.stamp_ns);
  return s;
}

StatusMsg from_wire(const msgs::MissionStatus& s) {
  StatusMsg m;
  m.phase = static_cast<Phase>(s.phase());
  m.step = s.step();
  m.t = s.t();
  m.completeness = s.completeness();
  m.inspected = s.inspected();
  m.target_count = s.target_count();
  m.uav_count = s.uav_count();
  m.alive = s.alive();
  m.wall_elapsed = s.wall_elapsed();
  m.message = s.message();
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::AgentStatus to_wire(const AgentHello& m) {
  msgs::AgentStatus s;
  s.sender(m.sender);
  s.phase(static_cast<std::uint8_t>(m.phase));
  s.pid(m.pid);
  s.host(m.host.substr(0, 64));
  s.start_ns(m.start_ns);
  s.peers_matched(m.peers_matched);
  s.stamp_ns(m.stamp_ns);
  return s;
}

AgentHello from_wire(const msgs::AgentStatus& s) {
  AgentHello m;
  m.sender = s.sender();
  m.phase = static_cast<AgentPhase>(s.phase());
  m.pid = s.pid();
  m.host = s.host();
  m.start_ns = s.start_ns();
  m.peers_matched = s.peers_matched();
  m.stamp_ns = s.stamp_ns();
  return m;
}

msgs::GroundTruth to_wire(const TruthMsg& m) {
  msgs::GroundTruth s;
  s.sender(kWorldSender);
  s.seq(m.seq);
  s.step(m.step);
  s.t(m.t);
  s.completeness(m.completeness);
  s.cost(m.cost);
  s.inspected(m.inspected);
  s.target_count(m.target_count);
  std::vector<double> p;
  for (const Vec3& x : m.p) p.insert(p.end(), {x.x(), x.y(), x.z()});
  s.p(std::move(p));
  s.alive(m.alive);
  s.problems(m.problems);
  s.first_event(m.first_event);
  std::vector<msgs::InspectionEvent> events;
  for (std::size_t k = 0; k < m.events.size() && k < kMaxTruthEvents; ++k) {
    msgs::InspectionEvent e;
    e.target(m.events[k].target);
    e.uav(m.events[k].uav);
    e.t(m.events[k].t);
    events.push_back(e);
  }
  s.events(std::move(events));
  s.wall_elapsed(m.wall_elapsed);
  s.stamp_ns(m.stamp_ns);
  return s;
}

TruthMsg from_wire(const msgs::GroundTruth& s) {
  TruthMsg m;
  m.seq = s.seq();
  m.step = s.step();
  m.t = s.t();
  m.completeness = s.completeness();
  m.cost = s.cost();
  m.inspected = s.inspected();
  m.target_count = s.target_count();
  for (std::size_t k = 0; k + 2 < s.p().size(); k += 3) {
    m.p.emplace_back(s.p()[k], s.p()[k + 1], s.p()[k + 2]);
  }
  m.alive = s.alive();
  m.problems = s.problems();
  m.first_event = s.first_event();
  for (const msgs::InspectionEvent& e : s.events())
    m.events.push_back({e.target(), e.uav(), e.t()});
  m.wall_elapsed = s.wall_elapsed();
  m.stamp_ns = s.stamp_ns();
  return m;
}

}  // namespace uavinspect::runtime
