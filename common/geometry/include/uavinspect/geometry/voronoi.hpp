#pragma once
/// @file voronoi.hpp The Voronoi cell of one generator in Q, eq. (8).
#include <span>
#include <vector>

#include "uavinspect/geometry/polytope.hpp"

namespace uavinspect {

struct Generator {
  int id = 0;
  Vec3 position;
};

enum class CellStatus {
  kOk,             ///< non-empty cell containing its generator
  kEmpty,          ///< nothing of Q is closer to the generator (generator far outside Q, or a
                   ///< coincident generator of rank >= 8, see voronoi_cell())
  kOutsideRegion,  ///< generator outside Q; the cell is Q's part closer to it (may not contain it)
};

struct VoronoiCell {
  ConvexPolytope polytope;
  std::vector<int> neighbours;  ///< ids of the generators that made a face (the set N_i), sorted
  CellStatus status = CellStatus::kOk;
};

/// eq. (8): V_i = {q in Q : |q - p_i| <= |q - p_j| for all j}, computed as Q cut by the bisector
/// half-spaces {q : (p_j - p_i).q <= (|p_j|^2 - |p_i|^2) / 2} with clip() (tolerance 1e-9 m).
/// `others` may hold every other generator (at any position, in any order); their ids must be
/// unique and differ from self_id (InputError otherwise, also for non-finite positions or a bad
/// region). Defined behaviour:
/// - Neighbours: N_i = the generators that made a face of positive area. A generator that only
///   touches V_i along an edge or at a vertex (zero-area contact, e.g. the diagonal neighbours
///   in a lattice) is not a neighbour, and neither is one whose face is thinner than 1e-9 m
///   (2 * area / perimeter; such a face is kept with source kSliverFace). Contacts whose width
///   is within a few times 1e-9 m of that threshold may be judged differently by the two cells
///   (N_i need not be symmetric then); take the union where symmetry matters.
/// - Efficiency: others are clipped in order of increasing distance |p_j - p_i| (ties by id),
///   and clipping stops once |p_j - p_i| > 2 (R + 1e-9), R = the largest distance from p_i to a
///   vertex of the current cell, since such a bisector cannot cut the cell. The result is exact
///   with all generators passed, at a cost near linear in the true neighbour count.
/// - Coincident generators (|p_i - p_j| < 1e-9 m) have no bisector; they are separated by axis
///   planes through p_i. The group {i} + {j coincident with i} is ranked by id (rank 0 = lowest);
///   two members of ranks r < s are separated along the axis of the lowest bit in which r and s
///   differ (bit 0: x, bit 1: y, bit 2: z) and the one whose bit is 0 keeps the low side, e.g.
///   x <= p_i.x. So for two generators the lower id keeps x <= p_i.x; a third member splits the
///   lower-id half along y, and so on: up to 8 coincident generators partition the space around
///   p_i into non-empty, non-overlapping cells. Members of rank >= 8 get an empty cell (kEmpty).
/// - Coincident others (|p_j - p_k| < 1e-9, neither coincident with p_i) are clipped once; the
///   face they make is shared out among them by the same rank rule (centred on the first one
///   clipped), `neighbours` lists every member owning a positive-area part of it, and the face's
///   source is the member owning the largest part.
/// - A generator exactly on Q's boundary counts as inside (kOk, its cell contains it).
/// - A generator outside Q gets kOutsideRegion with the part of Q closer to it (which does not
///   contain it), or kEmpty when no part of Q is closer to it than to some other generator.
VoronoiCell voronoi_cell(const Box& region, const Vec3& self, int self_id,
                         std::span<const Generator> others);

}  // namespace uavinspect
