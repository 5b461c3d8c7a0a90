#pragma once
/// @file voronoi.hpp The Voronoi cell of one generator in Q, eq. (8).
#include <span>
#include <vector>

#include "uavinspect/polytope.hpp"

namespace uavinspect {

struct Generator {
  int id = 0;
  Vec3 position;
};

enum class CellStatus {
  kOk,             ///< non-empty cell containing its generator
  kEmpty,          ///< nothing of Q is closer to the generator (generator far outside Q)
  kOutsideRegion,  ///< generator outside Q; the cell is Q's part closer to it (may not contain it)
};

struct VoronoiCell {
  ConvexPolytope polytope;
  std::vector<int> neighbours;  ///< ids of the generators that made a face (the set N_i)
  CellStatus status = CellStatus::kOk;
};

/// eq. (8): V_i = {q in Q : |q - p_i| <= |q - p_j| for all j}. `others` must not contain self_id.
/// Coincident generators (|p_i - p_j| < 1e-9 m) are separated deterministically by the plane
/// through p_i with normal e_x: the lower id keeps the side x <= p_i.x (then y, z if needed).
/// Only generators whose bisector can cut the current cell are clipped, so the cost is near
/// linear in the true neighbour count.
VoronoiCell voronoi_cell(const Box& region, const Vec3& self, int self_id,
                         std::span<const Generator> others);

}  // namespace uavinspect
