// Building the object W a scenario names: the built-in stand-in, a mesh file, or a point cloud
// reconstructed into a mesh; then rotation, scale, centring and offset, the orientation of its
// pieces, and the optional reference mesh placed the same way (docs/config.md, "object").
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "uavinspect/config/text.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {

using text::fail;
using text::fmt;
using text::yes_no;

namespace {

/// cos and sin of `deg` degrees, exact at multiples of 90.
std::pair<double, double> cos_sin_deg(double deg) {
  const double turns = deg / 90.0;
  if (turns == std::round(turns) && std::abs(turns) < 1e15) {
    const auto q = static_cast<long long>(std::round(turns)) % 4;
    constexpr std::array<std::pair<double, double>, 4> k{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
    return k[static_cast<std::size_t>((q + 4) % 4)];
  }
  const double r = deg * M_PI / 180.0;
  return {std::cos(r), std::sin(r)};
}

/// The object's mesh as read (built-in, mesh, or reconstruction), before it is placed; `cloud`
/// keeps a point cloud's normals.
SurfaceMesh read_object(const ScenarioConfig& config, MeshReport& report, PointCloud& cloud,
                        std::string& key) {
  const ObjectConfig& o = config.object;
  SurfaceMesh mesh;
  switch (o.kind) {
    case ObjectKind::kBuiltin:
      key = "object.builtin";
      if (o.builtin != "paper-standin") fail(config.source, key, o.builtin, "paper-standin");
      try {
        mesh = make_paper_standin(config.region);
      } catch (const InputError& e) {
        fail(config.source, key, o.builtin,
             std::string("a region that can hold the built-in object: ") + e.what());
      }
      report = MeshReport{};
      report.source = "builtin: " + o.builtin;
      report.input_vertices = mesh.vertices.size();
      report.input_faces = mesh.faces.size();
      report.closed = mesh.is_closed();
      break;
    case ObjectKind::kMesh:
      key = "object.mesh";
      try {
        mesh = load_mesh(o.file, &report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable triangle mesh: ") + e.what());
      }
      break;
    case ObjectKind::kPointCloud: {
      key = "object.point_cloud";
      try {
        cloud = load_point_cloud_with_normals(o.file);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable point cloud: ") + e.what());
      }
      ReconstructionOptions options;
      options.max_points = o.max_points;
      try {
        mesh = reconstruct_surface(cloud.points, options, &report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a point cloud that can be reconstructed into a surface: ") + e.what());
      }
      break;
    }
  }
  return mesh;
}

/// Rotation, scale, centring and offset of docs/config.md, "object", in that order, each step as
/// its own operation (so that an object without rotation is placed exactly as before it existed).
struct Placement {
  bool rotated = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  std::optional<Vec3> centring;
  Vec3 offset = Vec3::Zero();
  void apply(SurfaceMesh& m) const {
    if (rotated) {
      for (Vec3& v : m.vertices) v = rotation * v;
    }
    for (Vec3& v : m.vertices) v *= scale;
    if (centring) {
      for (Vec3& v : m.vertices) v += *centring;
    }
    for (Vec3& v : m.vertices) v += offset;
  }
};

Placement placement_of(const ScenarioConfig& config, const SurfaceMesh& read) {
  const ObjectConfig& o = config.object;
  Placement p;
  p.rotated = !o.rotate.identity();
  p.rotation = object_rotation(o.rotate);
  p.scale = o.scale;
  if (o.center_in_region) {
    SurfaceMesh m = read;
    p.apply(m);  // rotated and scaled (no centring, no offset yet)
    const Box bb = m.bounding_box();
    p.centring =
        Vec3{config.region.center().x() - bb.center().x(),
             config.region.center().y() - bb.center().y(), config.region.lo.z() - bb.lo.z()};
  }
  p.offset = o.offset;
  return p;
}

std::string rotation_text(const ObjectRotation& r) {
  if (!r.up.empty()) return "rotate {up: " + r.up + "}, ";
  if (r.identity()) return "";
  return "rotate {axis: " + fmt(r.axis) + ", angle_deg: " + fmt(r.angle_deg) + "}, ";
}

void check_inside_region(const ScenarioConfig& config, const SurfaceMesh& mesh) {
  const ObjectConfig& o = config.object;
  const Box bb = mesh.bounding_box();
  const double tol = 1e-9 * (1.0 + config.region.diameter());
  if (!config.region.contains(bb.lo, tol) || !config.region.contains(bb.hi, tol)) {
    fail(config.source,
         o.rotate.identity() ? "object.scale/object.offset"
                             : "object.rotate/object.scale/object.offset",
         rotation_text(o.rotate) + "scale " + fmt(o.scale) + ", offset " + fmt(o.offset) +
             ", center_in_region " + yes_no(o.center_in_region),
         "the object's bounding box " + fmt(bb) + " to lie inside region Q " + fmt(config.region));
  }
}

/// An undecided piece of a reconstruction with at most this fraction of its area is removed.
constexpr double kDropUndecidedBelow = 1e-3;

/// Orients the placed mesh's pieces (docs/algorithm.md, "Orientation"); a point cloud with a
/// piece whose side cannot be told is refused, naming the pieces, unless the piece is small
/// (kDropUndecidedBelow), which is removed.
OrientationReport orient(const ScenarioConfig& config, const std::string& key,
                         const Placement& placement, const PointCloud& cloud, SurfaceMesh& read,
                         SurfaceMesh& mesh) {
  const ObjectConfig& o = config.object;
  OrientationOptions opt;
  opt.region = config.region;
  opt.from_above = o.sensor_side == SensorSide::kAbove;
  opt.keep_open_faces = o.kind == ObjectKind::kMesh;
  // A reconstruction's fragment too small to tell its side (the b9 airborne scan: one face of
  // 1.6 m^2 among ~43,000) is removed, and said so on the set-up line, not a reason to refuse.
  if (o.kind == ObjectKind::kPointCloud) opt.drop_undecided_below = kDropUndecidedBelow;
  if (!cloud.normals.empty()) {
    opt.vertex_normals = vertex_normals_from_cloud(read, cloud);
    for (Vec3& n : opt.vertex_normals) n = placement.rotation * n;
  }
  OrientationReport report = orient_outward(mesh, opt);
  if (const auto bad = report.undecided(); !bad.empty()) {
    fail(config.source, key, o.file.string(),
         "a surface each of whose pieces can be oriented outward (by the file's normals, or by "
         "rays that reach Q's walls or ceiling" +
             std::string(opt.from_above ? " going up" : "") + "); " + std::to_string(bad.size()) +
             " of " + std::to_string(report.pieces.size()) + " cannot: " + report.describe(bad) +
             ". Give normals in the file (x y z nx ny nz), object.sensor_side: above for an "
             "airborne scan, or remove those pieces (pieces of at most 0.1 % of the surface's "
             "area are removed by themselves)");
  }
  return report;
}

}  // namespace

Eigen::Matrix3d object_rotation(const ObjectRotation& r) {
  Vec3 axis = r.axis;
  double angle = r.angle_deg;
  if (!r.up.empty()) {
    // The rotation by 90 degrees (180 for -z) about x or y that turns the named axis into +z.
    const char a = r.up.back();
    const bool neg = r.up.front() == '-';
    axis = a == 'y' || a == 'z' ? Vec3::UnitX() : Vec3::UnitY();
    angle = a == 'z' ? (neg ? 180.0 : 0.0) : a == 'y' ? (neg ? -90.0 : 90.0) : (neg ? 90.0 : -90.0);
  }
  const Vec3 k = axis.normalized();
  const auto [c, s] = cos_sin_deg(angle);
  Eigen::Matrix3d kx;
  kx << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  // Rodrigues: R = c I + s [k]x + (1 - c) k k^T.
  return c * Eigen::Matrix3d::Identity() + s * kx + (1.0 - c) * (k * k.transpose());
}

LoadedObject load_placed_object(const ScenarioConfig& config) {
  const ObjectConfig& o = config.object;
  LoadedObject out;
  PointCloud cloud;
  std::string key;
  SurfaceMesh read = read_object(config, out.report, cloud, key);
  const std::string value = o.kind == ObjectKind::kBuiltin ? o.builtin : o.file.string();
  if (read.vertices.empty() || read.faces.empty()) {
    fail(config.source, key, value, "an object with at least one triangle");
  }
  const Placement placement = placement_of(config, read);
  out.mesh = read;
  placement.apply(out.mesh);
  check_inside_region(config, out.mesh);
  if (o.kind != ObjectKind::kBuiltin) {
    out.orientation = orient(config, key, placement, cloud, read, out.mesh);
    out.report.notes.push_back("orientation: " + out.orientation.summary());
  }
  if (!o.reference_mesh.empty()) {
    try {
      out.reference = load_mesh(o.reference_mesh);
    } catch (const InputError& e) {
      fail(config.source, "object.reference_mesh", o.reference_mesh.string(),
           std::string("a readable triangle mesh: ") + e.what());
    }
    placement.apply(*out.reference);
  }
  return out;
}

SurfaceMesh load_object(const ScenarioConfig& config, MeshReport* report) {
  LoadedObject o = load_placed_object(config);
  if (report != nullptr) *report = o.report;
  return std::move(o.mesh);
}

}  // namespace uavinspect
