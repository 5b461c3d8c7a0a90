#pragma once
/// @file object_model.hpp The object of interest W (paper Section III-B): a triangle mesh K, the
/// target set Q_T = vertices U facet centres, outward normals, and distance queries to the surface.
/// CGAL stays inside the .cpp files; this header is CGAL-free.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uavinspect/geometry/box.hpp"

namespace uavinspect {

struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;  ///< counter-clockwise seen from outside when closed
  [[nodiscard]] Box bounding_box() const;
  [[nodiscard]] double area() const;
  /// True when every edge is shared by exactly two faces (a closed 2-manifold).
  [[nodiscard]] bool is_closed() const;
  /// Signed volume (positive for outward-oriented closed meshes).
  [[nodiscard]] double signed_volume() const;
};

/// What a loader had to repair, reported to the user.
struct MeshReport {
  std::string source;
  std::size_t input_vertices = 0, input_faces = 0;
  std::size_t removed_duplicate_vertices = 0;  ///< exact duplicates merged
  /// Faces dropped: repeated or collinear vertices, and duplicates (same vertex set) of others.
  std::size_t removed_degenerate_faces = 0;
  bool closed = false;
  bool reoriented = false;  ///< faces were flipped so normals point outward
  std::vector<std::string> notes;
};

/// Reads OFF, OBJ, PLY or STL (by extension, case-insensitive) with CGAL's I/O. Polygon soups
/// that are not manifold are repaired (duplicate points merged, degenerate faces dropped,
/// orientation made consistent; closed meshes oriented outward). Throws InputError naming the file.
/// Orientation: each closed connected component is oriented so its signed volume is positive
/// (outward; nested cavities are not detected). An open component keeps the orientation of the
/// majority of its input faces, so for open meshes "outward" is the side the file's faces face.
SurfaceMesh load_mesh(const std::filesystem::path& file, MeshReport* report = nullptr);
/// Writes OFF, OBJ, PLY (ASCII) or STL (ASCII) by extension, with 17 significant digits.
/// Throws InputError on an unknown extension, a bad face index or a write failure.
void save_mesh(const std::filesystem::path& file, const SurfaceMesh& mesh);

/// The repair pipeline of load_mesh applied to an in-memory polygon soup (indices into `points`):
/// exact duplicate points merged, polygons with repeated or collinear vertices and duplicate
/// polygons dropped, unused points removed, orientation made consistent as in load_mesh, and
/// polygons with more than three vertices triangulated. Fills `report` (except `source`).
/// Throws InputError if an index is out of range or no face remains.
SurfaceMesh mesh_from_polygon_soup(const std::vector<Vec3>& points,
                                   std::vector<std::vector<std::size_t>> polygons,
                                   MeshReport* report = nullptr);

/// Reads an XYZ (x y z [nx ny nz] per line; blank lines and '#' comments skipped; normals are
/// ignored here, see load_point_cloud_with_normals) or PLY (vertex element) point cloud, by
/// extension (case-insensitive), in metres. Throws InputError naming the file (and line) for an
/// unknown extension, a missing file, a bad line or no points.
std::vector<Vec3> load_point_cloud(const std::filesystem::path& file);
/// A point cloud with the normals its file gives: `normals` is empty, or has one unit normal per
/// point (XYZ lines of six numbers, normalised; a zero normal stays zero).
struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};
/// As load_point_cloud, keeping the normals of an XYZ file whose lines all have six numbers (PLY
/// normals are not read: `normals` is then empty).
PointCloud load_point_cloud_with_normals(const std::filesystem::path& file);

struct ReconstructionOptions {
  std::size_t max_points = 20000;   ///< points beyond this are subsampled (grid) before meshing
  double radius_ratio_bound = 5.0;  ///< CGAL advancing-front priority bound
  double beta = 0.52;               ///< CGAL advancing-front angle bound [rad]
};
/// Delaunay-based surface reconstruction (CGAL advancing front) of a point cloud on a surface
/// (Section III-B). More than max_points points are first thinned on a regular grid (one point
/// per cell, the one nearest the cell centre; the cell grows until the budget is met). The facets
/// go through mesh_from_polygon_soup, so a closed result is oriented outward; an open one is
/// turned so that its area-weighted normals point away from its bounding-box centre overall.
/// `report->closed` tells whether it is closed. Throws InputError for fewer than 4 points,
/// non-finite points, bad options or an empty reconstruction.
SurfaceMesh reconstruct_surface(const std::vector<Vec3>& points,
                                const ReconstructionOptions& options = {},
                                MeshReport* report = nullptr);

/// The built-in stand-in for the paper's structure: a box 156 x 78 x 26 m standing on the ground
/// (no bottom face), centred in x-y in `region`; 52 vertices + 80 facets = exactly 132 targets.
SurfaceMesh make_paper_standin(const Box& region);

/// Target set Q_T with outward unit normals and the facets built from it. "Outward" is the side
/// the counter-clockwise faces point to: outward for closed meshes from load_mesh and for the
/// stand-in; for other open meshes, the orientation the faces were given.
struct TargetSet {
  std::vector<Vec3> points;   ///< q_T^l: mesh vertices first, then facet centres
  std::vector<Vec3> normals;  ///< outward unit normals (vertex: area-weighted mean of its faces)
  /// facet f: target ids of its three vertices and of its centre (Section VI-B).
  std::vector<std::array<int, 4>> facets;
  std::size_t vertex_count = 0;
  [[nodiscard]] std::size_t size() const { return points.size(); }
};
/// Builds Q_T = vertices U facet centres (Section III-B). Throws InputError for a face index out of
/// range, a zero-area facet or a vertex used by no facet (it would have no normal).
TargetSet make_targets(const SurfaceMesh& mesh);

/// qbar_l = q_l + offset * n_l (Section V-B, Fig. 2); offset in metres.
/// Throws InputError if targets.normals and targets.points differ in size.
std::vector<Vec3> project_targets(const TargetSet& targets, double offset);

/// How SurfaceDistance::inside() decides (docs/algorithm.md, "Inside the object").
enum class InsideRule {
  kRayParity,         ///< closed mesh: parity of an upward ray's crossings
  kGroundParity,      ///< open only along the ground z = min z (the stand-in): the same parity,
                      ///< the ground closing the volume; below it is outside
  kWindingNumber,     ///< holes away from the ground (a scan's reconstruction): |generalised
                      ///< winding number| >= 1/2; below the ground or outside the bounding box
                      ///< is outside
  kUpwardParity,      ///< a modelled open mesh an airborne scan was taken of (its reference
                      ///< mesh): parity of an upward ray's crossings (below the ground is inside)
  kCoveredFromAbove,  ///< an airborne scan's reconstruction (object.sensor_side: above): inside
                      ///< when an upward ray meets the surface at all, so the solid is all the
                      ///< sensor could not see from above; a roof reconstructed as a thin slab
                      ///< (two sheets, an even count) still covers what lies under it
};
/// The rule for a mesh: kRayParity when closed (every edge in two faces), kGroundParity when
/// every boundary edge lies on the plane z = min z (within 1e-9 of the mesh's size), otherwise
/// kWindingNumber.
InsideRule inside_rule_of(const SurfaceMesh& mesh);

/// Distance queries to the real surface (CGAL AABB tree), and inside tests.
class SurfaceDistance {
 public:
  /// Builds the AABB tree (with accelerated distance queries) over a copy of the mesh's faces.
  /// Throws InputError if the mesh has no face or a face index is out of range. All queries are
  /// const and safe to call from several threads at once.
  /// `rule`: the inside rule; none: inside_rule_of(mesh).
  explicit SurfaceDistance(const SurfaceMesh& mesh, std::optional<InsideRule> rule = {});
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;
  /// Unsigned distance from x to the nearest point of the surface [m].
  [[nodiscard]] double distance(const Vec3& x) const;
  [[nodiscard]] Vec3 closest_point(const Vec3& x) const;
  /// For a closed mesh: inside the solid. For an open mesh standing on the ground (the stand-in):
  /// inside the volume bounded by the mesh and the plane z = min z (ray cast upward, odd count).
  /// For a mesh with holes elsewhere: |winding(x)| >= 1/2 (see InsideRule), decided in about
  /// O(log faces) by WindingTree::at_least_half with the brute force's answer. For an airborne
  /// scan (kCoveredFromAbove): an upward ray meets the surface.
  [[nodiscard]] bool inside(const Vec3& x) const;
  /// The rule inside() uses for this mesh.
  [[nodiscard]] InsideRule rule() const;
  /// The generalised winding number of the mesh at x (1 inside, 0 outside a closed, outward
  /// oriented mesh; O(faces)).
  [[nodiscard]] double winding(const Vec3& x) const;
  /// True when the closed segment a-b meets a triangle of the surface (exact predicates).
  [[nodiscard]] bool segment_meets(const Vec3& a, const Vec3& b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavinspect
