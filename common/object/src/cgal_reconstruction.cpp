// Surface reconstruction of the object of interest from its point cloud Q_c (paper Section
// III-B, "Delaunay triangulation method" [36]) with CGAL's advancing-front reconstruction, which
// selects facets of the 3D Delaunay triangulation of the points.
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct CellHash {
  std::size_t operator()(const CellKey& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(c.j) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.k) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// One point per occupied cell of a grid of spacing h anchored at `lo`: the one nearest the
// cell centre (ties: the earlier point). Returns indices in order of first occupancy, so the
// result depends only on the input order (deterministic).
std::vector<std::size_t> grid_subsample(const std::vector<Vec3>& points, const Vec3& lo, double h) {
  std::unordered_map<CellKey, std::size_t, CellHash> cell_slot;
  std::vector<std::size_t> chosen;
  std::vector<double> best;
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec3 s = (points[n] - lo) / h;
    const CellKey key{static_cast<std::int64_t>(std::floor(s.x())),
                      static_cast<std::int64_t>(std::floor(s.y())),
                      static_cast<std::int64_t>(std::floor(s.z()))};
    const Vec3 centre(static_cast<double>(key.i) + 0.5, static_cast<double>(key.j) + 0.5,
                      static_cast<double>(key.k) + 0.5);
    const double d = (s - centre).squaredNorm();
    const auto [it, inserted] = cell_slot.try_emplace(key, chosen.size());
    if (inserted) {
      chosen.push_back(n);
      best.push_back(d);
    } else if (d < best[it->second]) {
      chosen[it->second] = n;
      best[it->second] = d;
    }
  }
  return chosen;
}

// Throws InputError for bad options or fewer than 4 (finite) points; returns the bounding box.
Box check_cloud(const std::vector<Vec3>& points, const ReconstructionOptions& options) {
  if (options.max_points < 4) {
    std::ostringstream msg;
    msg << "reconstruct_surface: max_points = " << options.max_points << "; expected at least 4";
    throw InputError(msg.str());
  }
  if (!(options.radius_ratio_bound > 0.0) || !(options.beta > 0.0)) {
    std::ostringstream msg;
    msg << "reconstruct_surface: radius_ratio_bound = " << options.radius_ratio_bound
        << ", beta = " << options.beta << "; expected both > 0";
    throw InputError(msg.str());
  }
  if (points.size() < 4) {
    std::ostringstream msg;
    msg << "reconstruct_surface: " << points.size() << " points; expected at least 4";
    throw InputError(msg.str());
  }
  Box box{points.front(), points.front()};
  for (std::size_t n = 0; n < points.size(); ++n) {
    if (!points[n].allFinite()) {
      std::ostringstream msg;
      msg << "reconstruct_surface: point " << n << " has a non-finite coordinate";
      throw InputError(msg.str());
    }
    box.lo = box.lo.cwiseMin(points[n]);
    box.hi = box.hi.cwiseMax(points[n]);
  }
  return box;
}

// The points the reconstruction runs on: all of them, or a grid subsample within max_points.
std::vector<Point> reconstruction_points(const std::vector<Vec3>& points, const Box& box,
                                         std::size_t max_points, std::vector<std::string>& notes) {
  std::vector<Point> pts;
  if (points.size() > max_points) {
    // Points on a surface fill about area / h^2 cells: start from that estimate and grow h
    // until the budget is met (bounded: h reaches the diameter after < 60 steps).
    const double diameter = (box.hi - box.lo).norm();
    double h = diameter / (2.0 * std::sqrt(static_cast<double>(max_points)));
    std::vector<std::size_t> idx = grid_subsample(points, box.lo, h);
    for (int iter = 0; iter < 200 && idx.size() > max_points; ++iter) {
      h *= 1.1;
      idx = grid_subsample(points, box.lo, h);
    }
    pts.reserve(idx.size());
    for (const std::size_t n : idx) pts.emplace_back(points[n].x(), points[n].y(), points[n].z());
    std::ostringstream note;
    note << "subsampled " << points.size() << " points to " << pts.size() << " on a grid of " << h
         << " m";
    notes.push_back(note.str());
  } else {
    pts.reserve(points.size());
    for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  }
  return pts;
}

}  // namespace

SurfaceMesh reconstruct_surface(const std::vector<Vec3>& points,
                                const ReconstructionOptions& options, MeshReport* report) {
  const Box box = check_cloud(points, options);
  std::vector<std::string> notes;
  const std::vector<Point> pts = reconstruction_points(points, box, options.max_points, notes);

  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets),
                                               options.radius_ratio_bound, options.beta);
  if (facets.empty())
    throw InputError("reconstruct_surface: the advancing-front reconstruction of " +
                     std::to_string(pts.size()) +
                     " points produced no facet; expected points sampling a surface");
  notes.push_back("advancing-front reconstruction produced " + std::to_string(facets.size()) +
                  " facets from " + std::to_string(pts.size()) + " points");

  std::vector<Vec3> vs;
  vs.reserve(pts.size());
  for (const Point& p : pts) vs.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(facets.size());
  for (const auto& f : facets) polys.push_back({f[0], f[1], f[2]});

  MeshReport local;
  MeshReport& r = report != nullptr ? *report : local;
  SurfaceMesh mesh = mesh_from_polygon_soup(std::move(vs), std::move(polys), &r);
  if (!r.closed) {
    // An open reconstruction (e.g. a structure standing on the ground, sampled without its base)
    // has no inside to orient against: take the orientation whose area-weighted normals point
    // away from the centre of the bounding box, on the whole.
    const Vec3 c = mesh.bounding_box().center();
    double outwardness = 0.0;
    for (const auto& f : mesh.faces) {
      const Vec3& a = mesh.vertices[static_cast<std::size_t>(f[0])];
      const Vec3& b = mesh.vertices[static_cast<std::size_t>(f[1])];
      const Vec3& d = mesh.vertices[static_cast<std::size_t>(f[2])];
      outwardness += (b - a).cross(d - a).dot((a + b + d) / 3.0 - c);
    }
    if (outwardness < 0.0) {
      for (auto& f : mesh.faces) std::swap(f[1], f[2]);
      r.notes.push_back("open surface: all faces flipped so normals point away from its centre");
    }
  }
  r.source = "reconstruction";
  r.input_vertices = points.size();
  r.notes.insert(r.notes.begin(), notes.begin(), notes.end());
  return mesh;
}

}  // namespace uavinspect
