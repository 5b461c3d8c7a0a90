#pragma once
/// @file orientation.hpp Which side of a surface is outside, decided per
/// connected piece by methods that do not depend on how much of the object a scan covered:
/// a closed piece by its signed volume, an open one by the normals its file gave, or else by
/// visibility from the region: rays from the piece that reach Q's walls or ceiling without
/// meeting the surface come from outside (docs/algorithm.md, "Orientation"). And the
/// independent check every run reports: how many target normals point into the solid.
/// CGAL-free (the ray queries are SurfaceDistance's).
#include <cstddef>
#include <string>
#include <vector>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect {

/// How a piece's orientation was decided.
enum class PieceMethod {
  kVolume,       ///< closed: the signed volume is positive
  kFileNormals,  ///< the point cloud's normals (area-weighted agreement)
  kVisibility,   ///< rays that leave Q through its walls or ceiling
  kFileFaces,    ///< a loaded open mesh: the orientation of the file's faces, kept
  kUndecided,    ///< none of them decided
};
const char* to_string(PieceMethod m);

struct PieceOrientation {
  std::size_t faces = 0;
  double area = 0.0;  ///< [m^2]
  Box bounds;
  bool closed = false;
  PieceMethod method = PieceMethod::kUndecided;
  bool flipped = false;
  /// The evidence for the side the faces had (outward) and the other one (inward), each a sum
  /// of areas [m^2] (volume: 6 |V| on one side); the visibility's, for a piece it only audited.
  double outward = 0.0, inward = 0.0;
  /// kFileFaces: the visibility disagrees with the file's faces (a warning).
  bool disputed = false;
  /// Undecided and small enough to be removed (OrientationOptions::drop_undecided_below): its
  /// faces are no longer in the mesh.
  bool dropped = false;
};

struct OrientationOptions {
  Box region;               ///< Q; rays that leave it through its floor (the ground) count not
  bool from_above = false;  ///< an airborne scan: only upward rays
  /// One normal per mesh vertex from the file (zero: none there); empty: no file normals.
  std::vector<Vec3> vertex_normals;
  /// A loaded mesh: open pieces keep their faces' orientation; visibility is only an audit.
  bool keep_open_faces = false;
  /// One side's evidence must be at least this many times the other's to decide.
  double decisive_ratio = 2.0;
  /// An undecided piece whose area is at most this fraction of the whole surface's is removed
  /// from the mesh (a reconstruction's fragment, too small to tell its side); 0: none is.
  double drop_undecided_below = 0.0;
};

struct OrientationReport {
  std::vector<PieceOrientation> pieces;  ///< by their first face, in face order
  std::size_t flipped_faces = 0;
  std::size_t dropped_faces = 0;  ///< faces of the dropped pieces, removed from the mesh
  /// Undecided pieces that were not dropped.
  [[nodiscard]] std::vector<std::size_t> undecided() const;
  [[nodiscard]] std::vector<std::size_t> dropped() const;
  [[nodiscard]] std::vector<std::size_t> disputed() const;
  /// One line: pieces by method, flipped faces, disputed pieces.
  [[nodiscard]] std::string summary() const;
  /// "piece 3 (120 faces, 410 m^2, bounding box {...}: outward 51 m^2, inward 49 m^2)" for the
  /// first `max_named` of `which`, and how many more.
  [[nodiscard]] std::string describe(const std::vector<std::size_t>& which,
                                     std::size_t max_named = 5) const;
};

/// Orients every connected piece of `mesh` (faces joined by edges with exactly two faces)
/// outward, flipping whole pieces. Never throws for an undecided piece: the caller reads
/// report.undecided() (load_object refuses a point cloud with one, naming them).
OrientationReport orient_outward(SurfaceMesh& mesh, const OrientationOptions& options);

/// The file's normals at the mesh's vertices: for each vertex, the normal of the cloud point at
/// exactly its position (a reconstruction's vertices are cloud points), zero where none.
std::vector<Vec3> vertex_normals_from_cloud(const SurfaceMesh& mesh, const PointCloud& cloud);

/// The independent check: targets whose normal points into the solid, i.e. q + probe n is
/// inside `solid` (SurfaceDistance::inside, which does not depend on the orientation of the
/// faces: ray parity, or |winding number| >= 1/2).
struct NormalsCheck {
  std::size_t targets = 0;
  std::size_t inward = 0;            ///< q + probe n inside
  std::size_t projected_inside = 0;  ///< qbar = q + offset n inside (a viewpoint in the solid)
  double probe = 0.0;                ///< [m]
};
NormalsCheck check_normals(const TargetSet& targets, const std::vector<Vec3>& projected,
                           const SurfaceDistance& solid, double probe);
/// The probe distance of check_normals for a mesh: 1e-3 of its bounding box's diagonal [m].
double normals_probe(const SurfaceMesh& mesh);

}  // namespace uavinspect
