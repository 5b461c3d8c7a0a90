// Building the object W a scenario names: the built-in stand-in, a mesh file, or a point cloud
// reconstructed into a mesh; then scale, offset and centring (docs/config.md, "object").
#include "uavinspect/config/text.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {

using text::fail;
using text::fmt;
using text::yes_no;

SurfaceMesh load_object(const ScenarioConfig& config, MeshReport* report) {
  const ObjectConfig& o = config.object;
  SurfaceMesh mesh;
  std::string key;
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
      if (report != nullptr) {
        *report = MeshReport{};
        report->source = "builtin: " + o.builtin;
        report->input_vertices = mesh.vertices.size();
        report->input_faces = mesh.faces.size();
        report->closed = mesh.is_closed();
      }
      break;
    case ObjectKind::kMesh:
      key = "object.mesh";
      try {
        mesh = load_mesh(o.file, report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable triangle mesh: ") + e.what());
      }
      break;
    case ObjectKind::kPointCloud: {
      key = "object.point_cloud";
      std::vector<Vec3> points;
      try {
        points = load_point_cloud(o.file);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable point cloud: ") + e.what());
      }
      ReconstructionOptions options;
      options.max_points = o.max_points;
      try {
        mesh = reconstruct_surface(points, options, report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a point cloud that can be reconstructed into a surface: ") + e.what());
      }
      break;
    }
  }
  const std::string value = o.kind == ObjectKind::kBuiltin ? o.builtin : o.file.string();
  if (mesh.vertices.empty() || mesh.faces.empty()) {
    fail(config.source, key, value, "an object with at least one triangle");
  }
  for (Vec3& v : mesh.vertices) v *= o.scale;
  if (o.center_in_region) {
    const Box bb = mesh.bounding_box();
    const Vec3 shift{config.region.center().x() - bb.center().x(),
                     config.region.center().y() - bb.center().y(),
                     config.region.lo.z() - bb.lo.z()};
    for (Vec3& v : mesh.vertices) v += shift;
  }
  for (Vec3& v : mesh.vertices) v += o.offset;
  const Box bb = mesh.bounding_box();
  const double tol = 1e-9 * (1.0 + config.region.diameter());
  if (!config.region.contains(bb.lo, tol) || !config.region.contains(bb.hi, tol)) {
    fail(config.source, "object.scale/object.offset",
         "scale " + fmt(o.scale) + ", offset " + fmt(o.offset) + ", center_in_region " +
             yes_no(o.center_in_region),
         "the object's bounding box " + fmt(bb) + " to lie inside region Q " + fmt(config.region));
  }
  return mesh;
}

}  // namespace uavinspect
