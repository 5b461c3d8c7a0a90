// The Voronoi cell of one generator in the box Q, eq. (8): Q cut by bisector half-spaces, nearest
// generators first, stopping when no farther bisector can reach the cell. See voronoi.hpp.
#include "uavinspect/geometry/voronoi.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <utility>

namespace uavinspect {
namespace {

constexpr double kClipTol = 1e-9;     // [m] classification tolerance of clip()
constexpr double kCoincident = 1e-9;  // [m] generators closer than this have no bisector

struct Candidate {
  double dist;  // |p_j - p_i|
  int index;    // into others
  int id;
};

// Coincidence tie rule of voronoi.hpp. For the members of ranks `mine` and `theirs` of one
// coincident group centred at c: sets *h to the half-space `mine` keeps and returns true, or
// returns false when the pair imposes nothing on `mine`. *empty becomes true when `mine` loses
// everything (ranks differing only in bits >= 3, `mine` the higher).
bool tie_halfspace(const Vec3& c, int mine, int theirs, HalfSpace* h, bool* empty) {
  const int bit = std::countr_zero(static_cast<unsigned>(mine ^ theirs));
  if (bit >= 3) {
    if (mine > theirs) *empty = true;
    return false;
  }
  const double sign = ((mine >> bit) & 1) == 0 ? 1.0 : -1.0;  // bit 0: keep the low side
  h->normal = Vec3::Zero();
  h->normal[bit] = sign;
  h->offset = sign * c[bit];
  return true;
}

// Sutherland-Hodgman clip of a planar polygon by a half-space (exact tolerance 0 suffices here:
// the result is only measured).
void clip_polygon(std::vector<Vec3>& poly, const HalfSpace& h, std::vector<Vec3>& tmp) {
  tmp.clear();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = poly[k];
    const Vec3& b = poly[(k + 1) % n];
    const double da = h.signed_distance(a);
    const double db = h.signed_distance(b);
    if (da <= 0.0) tmp.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
      tmp.push_back(a + (da / (da - db)) * (b - a));
    }
  }
  poly.swap(tmp);
}

// True when the polygon is at least kClipTol thick (2 * area / perimeter >= tol); *area is set.
bool has_positive_area(const std::vector<Vec3>& poly, double* area) {
  *area = 0.0;
  if (poly.size() < 3) return false;
  Vec3 cross_sum = Vec3::Zero();
  double perimeter = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec3& a = poly[k];
    const Vec3& b = poly[(k + 1) % poly.size()];
    perimeter += (b - a).norm();
    if (k >= 1 && k + 1 < poly.size()) cross_sum += (a - poly[0]).cross(b - poly[0]);
  }
  *area = 0.5 * cross_sum.norm();
  return *area > 0.0 && 2.0 * *area >= kClipTol * perimeter;
}

std::string position_text(const Vec3& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

// Throws InputError unless self and every other generator are finite and the ids are unique and
// different from self_id.
void check_generators(const Vec3& self, int self_id, std::span<const Generator> others) {
  if (!self.allFinite()) {
    throw InputError("voronoi_cell: generator " + std::to_string(self_id) + " position " +
                     position_text(self) + "; expected finite coordinates");
  }
  thread_local std::vector<int> ids;
  ids.clear();
  for (const Generator& g : others) {
    if (g.id == self_id || !g.position.allFinite()) {
      throw InputError("voronoi_cell: others holds generator " + std::to_string(g.id) + " at " +
                       position_text(g.position) + "; expected finite positions and ids " +
                       "different from self_id " + std::to_string(self_id));
    }
    ids.push_back(g.id);
  }
  std::sort(ids.begin(), ids.end());
  if (const auto dup = std::adjacent_find(ids.begin(), ids.end()); dup != ids.end()) {
    throw InputError("voronoi_cell: others holds id " + std::to_string(*dup) +
                     " twice; expected unique generator ids");
  }
}

// A generator handled by the bisector pass, and the group representative it was merged into
// (itself when clipped).
struct Handled {
  int order_pos;
  int rep;  // order_pos of the representative
};

// The cell being cut: Q cut by half-spaces, nearest generators first. `order` holds the other
// generators by distance from self (ties by id); the steps run in the order voronoi_cell() calls
// them.
struct CellCut {
  const Vec3& self;
  int self_id;
  std::span<const Generator> others;
  const std::vector<Candidate>& order;
  ConvexPolytope cur;
  ConvexPolytope next;

  // Applies one half-space; the cell is in `cur` afterwards unless the result is kEmpty.
  ClipResult cut(const HalfSpace& h, int source) {
    const ClipResult r = clip_into(cur, h, source, next, kClipTol);
    if (r == ClipResult::kClipped) std::swap(cur, next);
    return r;
  }

  // Generators coincident with self: axis planes by the rank rule (they come first in `order`).
  // Sets `first` past them; false when the cell is empty.
  bool cut_coincident(std::size_t& first) {
    first = 0;
    while (first < order.size() && order[first].dist < kCoincident) ++first;
    if (first == 0) return true;
    thread_local std::vector<int> group;  // ids of self and its coincident generators
    group.clear();
    group.push_back(self_id);
    for (std::size_t k = 0; k < first; ++k) group.push_back(order[k].id);
    std::sort(group.begin(), group.end());
    const auto rank_of = [](int id) {
      return static_cast<int>(std::lower_bound(group.begin(), group.end(), id) - group.begin());
    };
    const int mine = rank_of(self_id);
    for (std::size_t k = 0; k < first; ++k) {
      HalfSpace h;
      bool lost = false;
      if (tie_halfspace(self, mine, rank_of(order[k].id), &h, &lost) &&
          cut(h, order[k].id) == ClipResult::kEmpty) {
        return false;
      }
      if (lost) return false;
    }
    return true;
  }

  // Bisectors, nearest first, from order[first] on, until no farther bisector can reach the
  // cell. `handled` records the generators handled (in order of distance) and the group
  // representative each was merged into. False when the cell is empty.
  bool cut_bisectors(std::size_t first, std::vector<Handled>& handled) {
    handled.clear();
    double reach = cur.max_distance_from(self);
    for (std::size_t k = first; k < order.size(); ++k) {
      const Candidate& c = order[k];
      if (c.dist > 2.0 * (reach + kClipTol)) break;  // this and all farther bisectors miss the cell
      const Vec3& pj = others[static_cast<std::size_t>(c.index)].position;
      int rep = -1;
      for (auto it = handled.rbegin(); it != handled.rend(); ++it) {
        const Candidate& o = order[static_cast<std::size_t>(it->order_pos)];
        if (c.dist - o.dist >= kCoincident) break;
        if ((others[static_cast<std::size_t>(o.index)].position - pj).norm() < kCoincident) {
          rep = it->rep;
          break;
        }
      }
      if (rep >= 0) {  // coincident with a generator already clipped: same bisector
        handled.push_back({static_cast<int>(k), rep});
        continue;
      }
      handled.push_back({static_cast<int>(k), static_cast<int>(k)});
      HalfSpace h;
      h.normal = (pj - self) / c.dist;
      h.offset = h.normal.dot(0.5 * (pj + self));
      const ClipResult r = cut(h, c.id);
      if (r == ClipResult::kEmpty) return false;
      if (r == ClipResult::kClipped) reach = cur.max_distance_from(self);
    }
    return true;
  }

  // Shares the face of a group of coincident others (order positions `members`, the
  // representative `rep` first clipped) among the members: the face goes to the member with the
  // largest share of it; every member with a share of positive area is added to `extra`.
  void share_face(int rep, std::vector<int>& members, std::vector<int>& extra) {
    const int rep_id = order[static_cast<std::size_t>(rep)].id;
    auto face = std::find_if(cur.faces.begin(), cur.faces.end(),
                             [rep_id](const PolytopeFace& f) { return f.source == rep_id; });
    if (face == cur.faces.end()) return;
    std::sort(members.begin(), members.end(), [this](int x, int y) {
      return order[static_cast<std::size_t>(x)].id < order[static_cast<std::size_t>(y)].id;
    });
    const std::size_t rep_index =
        static_cast<std::size_t>(order[static_cast<std::size_t>(rep)].index);
    const Vec3& centre = others[rep_index].position;
    int best_id = rep_id;
    double best_area = 0.0;
    std::vector<Vec3> poly;
    std::vector<Vec3> tmp;
    for (std::size_t r = 0; r < members.size(); ++r) {
      poly.clear();
      for (int v : face->vertices) poly.push_back(cur.vertices[static_cast<std::size_t>(v)]);
      bool lost = false;
      for (std::size_t s = 0; s < members.size() && !lost && !poly.empty(); ++s) {
        HalfSpace h;
        if (s != r && tie_halfspace(centre, static_cast<int>(r), static_cast<int>(s), &h, &lost)) {
          clip_polygon(poly, h, tmp);
        }
      }
      double area = 0.0;
      if (!lost && has_positive_area(poly, &area)) {
        const int id = order[static_cast<std::size_t>(members[r])].id;
        extra.push_back(id);
        if (area > best_area) {
          best_area = area;
          best_id = id;
        }
      }
    }
    face->source = best_id;
  }

  // Share the faces of coincident others among their group members; the ids given a share are
  // added to `extra`.
  void share_coincident_faces(const std::vector<Handled>& handled, std::vector<int>& extra) {
    extra.clear();
    for (std::size_t a = 0; a < handled.size(); ++a) {
      const int rep = handled[a].rep;
      if (handled[a].order_pos != rep) continue;
      thread_local std::vector<int> members;  // order positions
      members.clear();
      for (std::size_t b = a; b < handled.size(); ++b) {
        if (handled[b].rep == rep) members.push_back(handled[b].order_pos);
      }
      if (members.size() < 2) continue;
      share_face(rep, members, extra);
    }
  }
};

}  // namespace

VoronoiCell voronoi_cell(const Box& region, const Vec3& self, int self_id,
                         std::span<const Generator> others) {
  check_generators(self, self_id, others);
  thread_local std::vector<Candidate> order;
  order.clear();
  for (std::size_t k = 0; k < others.size(); ++k) {
    order.push_back({(others[k].position - self).norm(), static_cast<int>(k), others[k].id});
  }
  std::sort(order.begin(), order.end(), [](const Candidate& a, const Candidate& b) {
    return a.dist != b.dist ? a.dist < b.dist : a.id < b.id;
  });

  // make_box_polytope throws InputError for a bad region.
  CellCut cut{self, self_id, others, order, make_box_polytope(region), ConvexPolytope{}};
  VoronoiCell cell;
  std::size_t first = 0;
  thread_local std::vector<Handled> handled;
  if (!cut.cut_coincident(first) || !cut.cut_bisectors(first, handled)) {
    cell.status = CellStatus::kEmpty;
    return cell;
  }
  thread_local std::vector<int> extra;
  cut.share_coincident_faces(handled, extra);

  cell.neighbours = cut.cur.neighbour_ids();
  cell.neighbours.insert(cell.neighbours.end(), extra.begin(), extra.end());
  std::sort(cell.neighbours.begin(), cell.neighbours.end());
  cell.neighbours.erase(std::unique(cell.neighbours.begin(), cell.neighbours.end()),
                        cell.neighbours.end());
  cell.status = region.contains(self) ? CellStatus::kOk : CellStatus::kOutsideRegion;
  cell.polytope = std::move(cut.cur);
  return cell;
}

}  // namespace uavinspect
