#pragma once
/// @file object_model.hpp The object of interest W (paper Section III-B): a triangle mesh K, the
/// target set Q_T = vertices U facet centres, outward normals, and distance queries to the surface.
/// CGAL stays inside the .cpp files; this header is CGAL-free.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "uavinspect/box.hpp"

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
  std::size_t removed_duplicate_vertices = 0, removed_degenerate_faces = 0;
  bool closed = false;
  bool reoriented = false;  ///< faces were flipped so normals point outward
  std::vector<std::string> notes;
};

/// Reads OFF, OBJ, PLY or STL (by extension, case-insensitive) with CGAL's I/O. Polygon soups
/// that are not manifold are repaired (duplicate points merged, degenerate faces dropped,
/// orientation made consistent; closed meshes oriented outward). Throws InputError naming the file.
SurfaceMesh load_mesh(const std::filesystem::path& file, MeshReport* report = nullptr);
/// Writes OFF, OBJ, PLY (ASCII) or STL (ASCII) by extension. Throws InputError on failure.
void save_mesh(const std::filesystem::path& file, const SurfaceMesh& mesh);

/// Reads an XYZ (x y z [nx ny nz] per line) or PLY point cloud. Throws InputError.
std::vector<Vec3> load_point_cloud(const std::filesystem::path& file);

struct ReconstructionOptions {
  std::size_t max_points = 20000;  ///< points beyond this are subsampled (grid) before meshing
  double radius_ratio_bound = 5.0; ///< CGAL advancing-front priority bound
  double beta = 0.52;              ///< CGAL advancing-front angle bound [rad]
};
/// Delaunay-based surface reconstruction (CGAL advancing front) of a point cloud on a surface.
SurfaceMesh reconstruct_surface(const std::vector<Vec3>& points,
                                const ReconstructionOptions& options = {},
                                MeshReport* report = nullptr);

/// The built-in stand-in for the paper's structure: a box 156 x 78 x 26 m standing on the ground
/// (no bottom face), centred in x-y in `region`; 52 vertices + 80 facets = exactly 132 targets.
SurfaceMesh make_paper_standin(const Box& region);

/// Target set Q_T with outward unit normals and the facets built from it.
struct TargetSet {
  std::vector<Vec3> points;   ///< q_T^l: mesh vertices first, then facet centres
  std::vector<Vec3> normals;  ///< outward unit normals (vertex: area-weighted mean of its faces)
  /// facet f: target ids of its three vertices and of its centre (Section VI-B).
  std::vector<std::array<int, 4>> facets;
  std::size_t vertex_count = 0;
  [[nodiscard]] std::size_t size() const { return points.size(); }
};
TargetSet make_targets(const SurfaceMesh& mesh);

/// qbar_l = q_l + offset * n_l (Section V-B, Fig. 2).
std::vector<Vec3> project_targets(const TargetSet& targets, double offset);

/// Distance queries to the real surface (CGAL AABB tree), and inside tests for closed meshes.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const SurfaceMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;
  /// Unsigned distance from x to the nearest point of the surface [m].
  [[nodiscard]] double distance(const Vec3& x) const;
  [[nodiscard]] Vec3 closest_point(const Vec3& x) const;
  /// For a closed mesh: inside the solid. For an open mesh standing on the ground (the stand-in):
  /// inside the volume bounded by the mesh and the plane z = min z (ray cast upward, odd count).
  [[nodiscard]] bool inside(const Vec3& x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavinspect
