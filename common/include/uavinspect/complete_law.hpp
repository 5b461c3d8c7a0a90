#pragma once
/// @file complete_law.hpp The default control law ("complete"): the paper's structure (Voronoi
/// partition, Gaussian density on projected targets, neighbour bitsets, PD tracking) plus what
/// completion and safety need. docs/algorithm.md describes each addition and why.
#include <vector>

#include "uavinspect/agent_core.hpp"

namespace uavinspect {

class CompleteLaw {
 public:
  CompleteLaw(const World& world, int id);
  /// Re-weights b_l before the density integrals (hook for density shaping).
  void shape_weights(const InspectionBits& bits, std::vector<double>& weights) const;
  /// The command for this step; fills d.attraction / d.repulsion.
  Vec3 command(const AgentInput& in, AgentDiagnostics& d, const InspectionBits& bits,
               const std::vector<Generator>& others);

 private:
  const World& world_;
  int id_;
  int goal_ = -1;              ///< projected target being flown to, -1 none
  double quiet_time_ = 0.0;    ///< [s] slow and without new inspection
  bool goal_mode_ = false;
};

/// Limits a command to what the vehicle can do: |u| <= a_max, and no acceleration that would
/// take |v| above v_max within one step.
Vec3 limit_command(const Vec3& u, const Vec3& v, double v_max, double a_max, double dt);

}  // namespace uavinspect
