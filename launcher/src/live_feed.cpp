#include "uavinspect/launcher/live_feed.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "uavinspect/recorder/results.hpp"

namespace uavinspect::launcher {

using nlohmann::json;

LiveFeed::LiveFeed(const Box& region, int uavs) : region_(region), uavs_(uavs) {}

std::string LiveFeed::frame(const runtime::TruthMsg& m) {
  if (m.seq > next_seq_) missed_samples_ += m.seq - next_seq_;
  next_seq_ = std::max(next_seq_, m.seq + 1);
  if (m.first_event > next_event_) missed_events_ += m.first_event - next_event_;
  next_event_ = std::max<std::uint32_t>(
      next_event_, m.first_event + static_cast<std::uint32_t>(m.events.size()));
  json p = json::array();
  for (const Vec3& x : m.p) p.push_back({x.x(), x.y(), x.z()});
  json inspected = json::array();
  for (const runtime::InspectionEvent& e : m.events) inspected.push_back({e.target, e.uav, e.t});
  json agents = json::array();
  for (int i = 0; i < uavs_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    agents.push_back({{"alive", k < m.alive.size() && m.alive[k] != 0},
                      {"lost", k < m.problems.size() ? m.problems[k] : 0U}});
  }
  json f = {{"t", m.t},
            {"step", m.step},
            {"completeness", m.completeness},
            {"H", std::isfinite(m.cost) ? json(m.cost) : json(nullptr)},
            {"p", p},
            {"inspected", inspected},
            {"agents", agents},
            {"rtf", m.wall_elapsed > 0 ? m.t / m.wall_elapsed : 0.0},
            {"missed", {{"samples", missed_samples_}, {"inspections", missed_events_}}}};
  // The cells of the true positions once per slot of simulated time, as cells_series.json.
  const double slot = std::floor(m.t / kCellsSeriesStride + 1e-9);
  const bool finite =
      std::all_of(m.p.begin(), m.p.end(), [](const Vec3& x) { return x.allFinite(); });
  if (slot > cells_slot_ && finite && static_cast<int>(m.p.size()) == uavs_) {
    cells_slot_ = slot;
    f["cells"] = json::parse(cells_json(region_, m.p));
  }
  return f.dump();
}

}  // namespace uavinspect::launcher
