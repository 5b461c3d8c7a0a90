// Mesh and point-cloud I/O for the object model (paper Section III-B) with CGAL's readers, and the
// polygon-soup repair shared by the loaders and the surface reconstruction.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Polygon = std::vector<std::size_t>;
namespace PMP = CGAL::Polygon_mesh_processing;

enum class MeshFormat { kOff, kObj, kPly, kStl, kUnknown };

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

MeshFormat mesh_format(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  return MeshFormat::kUnknown;
}

const char* format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kStl:
      return "STL";
    case MeshFormat::kUnknown:
      break;
  }
  return "unknown";
}

InputError mesh_read_error(const std::filesystem::path& file, const std::string& reason) {
  return InputError(file.string() + ": cannot read mesh: " + reason +
                    "; expected a triangle mesh in OFF, OBJ, PLY or STL");
}

InputError mesh_write_error(const std::filesystem::path& file, const std::string& reason) {
  return InputError(file.string() + ": cannot write mesh: " + reason +
                    "; expected a file name ending in .off, .obj, .ply or .stl in a writable "
                    "directory");
}

InputError cloud_read_error(const std::filesystem::path& file, const std::string& reason) {
  return InputError(file.string() + ": cannot read point cloud: " + reason +
                    "; expected XYZ (x y z [nx ny nz] per line) or PLY vertices");
}

// Checks that the file can be opened before handing it to a parser (whose failures are terse).
std::string open_problem(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return "no such file";
  if (std::filesystem::is_directory(file, ec)) return "it is a directory";
  std::ifstream probe(file, std::ios::binary);
  if (!probe) return "cannot open the file";
  if (std::filesystem::file_size(file, ec) == 0 && !ec) return "the file is empty";
  return {};
}

Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

// True when `after` is a cyclic rotation of `before` (same orientation).
bool same_cycle(const std::vector<Point>& before, const std::vector<Point>& after) {
  if (before.size() != after.size() || before.empty()) return false;
  const std::size_t n = before.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (after[k] != before[0]) continue;
    bool all = true;
    for (std::size_t i = 0; i < n && all; ++i) all = after[(k + i) % n] == before[i];
    if (all) return true;
  }
  return false;
}

std::vector<Point> polygon_points(const std::vector<Point>& pts, const Polygon& poly) {
  std::vector<Point> out;
  out.reserve(poly.size());
  for (const std::size_t i : poly) out.push_back(pts[i]);
  return out;
}

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Orients every connected component: a closed one so that its signed volume is positive, an
// open one so that most of its polygons keep their input orientation (`before`).
void orient_components(const std::vector<Point>& pts, std::vector<Polygon>& polys,
                       const std::vector<std::vector<Point>>& before) {
  const std::size_t np = polys.size();
  std::vector<std::size_t> parent(np);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  struct Edge {
    std::size_t a, b, poly;
  };
  std::vector<Edge> edges;
  for (std::size_t p = 0; p < np; ++p) {
    const Polygon& poly = polys[p];
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const std::size_t a = poly[k], b = poly[(k + 1) % poly.size()];
      edges.push_back({std::min(a, b), std::max(a, b), p});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<bool> open_poly(np, false);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i != 2) {
      for (std::size_t k = i; k < j; ++k) open_poly[edges[k].poly] = true;
    }
    for (std::size_t k = i + 1; k < j; ++k) {
      const std::size_t r1 = find_root(parent, edges[i].poly),
                        r2 = find_root(parent, edges[k].poly);
      if (r1 != r2) parent[r1] = r2;
    }
    i = j;
  }
  std::vector<std::vector<std::size_t>> comps(np);
  for (std::size_t p = 0; p < np; ++p) comps[find_root(parent, p)].push_back(p);
  for (const auto& comp : comps) {
    if (comp.empty()) continue;
    const bool closed =
        std::none_of(comp.begin(), comp.end(), [&](std::size_t p) { return open_poly[p]; });
    bool flip = false;
    if (closed) {
      const Vec3 o = to_vec(pts[polys[comp.front()].front()]);
      double vol6 = 0.0;
      for (const std::size_t p : comp) {
        const Polygon& poly = polys[p];
        const Vec3 a = to_vec(pts[poly[0]]) - o;
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
          const Vec3 b = to_vec(pts[poly[k]]) - o, c = to_vec(pts[poly[k + 1]]) - o;
          vol6 += a.dot(b.cross(c));
        }
      }
      flip = vol6 < 0.0;
    } else {
      std::size_t kept = 0;
      for (const std::size_t p : comp) kept += same_cycle(before[p], polygon_points(pts, polys[p]));
      flip = 2 * kept < comp.size();
    }
    if (flip) {
      for (const std::size_t p : comp) std::reverse(polys[p].begin(), polys[p].end());
    }
  }
}

// Throws InputError for a non-finite coordinate, a face index out of range or no face at all.
void check_soup(const std::vector<Point>& pts, const std::vector<Polygon>& polys) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!std::isfinite(pts[i].x()) || !std::isfinite(pts[i].y()) || !std::isfinite(pts[i].z()))
      throw InputError("vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (std::size_t f = 0; f < polys.size(); ++f) {
    for (const std::size_t v : polys[f]) {
      if (v >= pts.size())
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                         " but there are only " + std::to_string(pts.size()) + " vertices");
    }
  }
  if (polys.empty()) throw InputError("the file has no faces");
}

// Degenerate polygons: repeated consecutive vertices removed; fewer than three distinct
// vertices left, or all vertices collinear (exact predicate), means the polygon is dropped.
void drop_degenerate(const std::vector<Point>& pts, std::vector<Polygon>& polys,
                     MeshReport& report) {
  std::vector<Polygon> kept;
  kept.reserve(polys.size());
  for (const Polygon& poly : polys) {
    Polygon q;
    for (const std::size_t v : poly)
      if (q.empty() || q.back() != v) q.push_back(v);
    while (q.size() > 1 && q.front() == q.back()) q.pop_back();
    bool degenerate = q.size() < 3;
    if (!degenerate) {
      degenerate = true;
      for (std::size_t k = 2; k < q.size() && degenerate; ++k)
        degenerate = CGAL::collinear(pts[q[0]], pts[q[1]], pts[q[k]]);
    }
    if (degenerate)
      ++report.removed_degenerate_faces;
    else
      kept.push_back(std::move(q));
  }
  polys = std::move(kept);
  if (report.removed_degenerate_faces > 0)
    report.notes.push_back("removed " + std::to_string(report.removed_degenerate_faces) +
                           " degenerate faces (repeated or collinear vertices)");
}

// Consistent orientation (closed components outward), counting the faces that were flipped;
// faces that needed no repair come out exactly as they went in.
void orient_soup(std::vector<Point>& pts, std::vector<Polygon>& polys, MeshReport& report) {
  std::vector<std::vector<Point>> before;
  before.reserve(polys.size());
  for (const Polygon& poly : polys) before.push_back(polygon_points(pts, poly));

  const std::size_t points_before = pts.size();
  if (!PMP::orient_polygon_soup(pts, polys))
    report.notes.push_back("duplicated " + std::to_string(pts.size() - points_before) +
                           " vertices at non-manifold or non-orientable places");
  orient_components(pts, polys, before);

  std::size_t flipped = 0;
  for (std::size_t p = 0; p < polys.size(); ++p) {
    flipped += !same_cycle(before[p], polygon_points(pts, polys[p]));
    // Reversals rotate a polygon; start it again at its input first vertex.
    Polygon& poly = polys[p];
    const auto first = std::find_if(poly.begin(), poly.end(),
                                    [&](std::size_t v) { return pts[v] == before[p][0]; });
    if (first != poly.end()) std::rotate(poly.begin(), first, poly.end());
  }
  if (flipped > 0) {
    report.reoriented = true;
    report.notes.push_back("flipped " + std::to_string(flipped) + " of " +
                           std::to_string(polys.size()) +
                           " faces for a consistent (closed: outward) orientation");
  }
}

// Triangles out: a polygon mesh is triangulated by CGAL, any other soup fan-triangulated.
SurfaceMesh triangulate_soup(const std::vector<Point>& pts, const std::vector<Polygon>& polys,
                             MeshReport& report) {
  SurfaceMesh out;
  const bool all_triangles =
      std::all_of(polys.begin(), polys.end(), [](const Polygon& p) { return p.size() == 3; });
  if (!all_triangles && PMP::is_polygon_soup_a_polygon_mesh(polys)) {
    CGAL::Surface_mesh<Point> sm;
    PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
    const std::size_t nf = sm.number_of_faces();
    if (!PMP::triangulate_faces(sm))
      report.notes.push_back("some polygons could not be triangulated exactly");
    report.notes.push_back("triangulated " + std::to_string(nf) + " polygons into " +
                           std::to_string(sm.number_of_faces()) + " triangles");
    out.vertices.reserve(sm.number_of_vertices());
    for (const auto v : sm.vertices()) out.vertices.push_back(to_vec(sm.point(v)));
    for (const auto f : sm.faces()) {
      std::array<int, 3> tri{};
      std::size_t k = 0;
      for (const auto h : CGAL::halfedges_around_face(sm.halfedge(f), sm))
        if (k < 3) tri[k++] = static_cast<int>(sm.target(h).idx());
      out.faces.push_back(tri);
    }
  } else {
    if (!all_triangles)
      report.notes.push_back("polygons fan-triangulated (the soup is not a polygon mesh)");
    out.vertices.reserve(pts.size());
    for (const Point& p : pts) out.vertices.push_back(to_vec(p));
    for (const Polygon& poly : polys)
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        out.faces.push_back(
            {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  }
  return out;
}

// The repair pipeline; throws InputError with a reason only (the caller adds the source).
SurfaceMesh repair_soup(std::vector<Point> pts, std::vector<Polygon> polys, MeshReport& report) {
  report.input_vertices = pts.size();
  report.input_faces = polys.size();
  report.removed_duplicate_vertices = 0;
  report.removed_degenerate_faces = 0;
  report.reoriented = false;
  report.closed = false;
  report.notes.clear();
  check_soup(pts, polys);

  report.removed_duplicate_vertices = PMP::merge_duplicate_points_in_polygon_soup(pts, polys);
  if (report.removed_duplicate_vertices > 0)
    report.notes.push_back("merged " + std::to_string(report.removed_duplicate_vertices) +
                           " duplicate vertices");
  drop_degenerate(pts, polys, report);
  const std::size_t dup = PMP::merge_duplicate_polygons_in_polygon_soup(pts, polys);
  if (dup > 0) {
    report.removed_degenerate_faces += dup;
    report.notes.push_back("removed " + std::to_string(dup) +
                           " duplicate faces (same vertices, either orientation)");
  }
  const std::size_t isolated = PMP::remove_isolated_points_in_polygon_soup(pts, polys);
  if (isolated > 0)
    report.notes.push_back("removed " + std::to_string(isolated) + " vertices used by no face");
  if (polys.empty()) throw InputError("no non-degenerate face remains after repair");

  orient_soup(pts, polys, report);
  SurfaceMesh out = triangulate_soup(pts, polys, report);
  report.closed = out.is_closed();
  if (!report.closed)
    report.notes.push_back("the mesh is open: normals follow the orientation of its faces");
  return out;
}

}  // namespace

SurfaceMesh mesh_from_polygon_soup(const std::vector<Vec3>& points,
                                   std::vector<std::vector<std::size_t>> polygons,
                                   MeshReport* report) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  MeshReport local;
  MeshReport& r = report != nullptr ? *report : local;
  try {
    return repair_soup(std::move(pts), std::move(polygons), r);
  } catch (const InputError& e) {
    throw InputError(std::string("mesh_from_polygon_soup: ") + e.what());
  }
}

SurfaceMesh load_mesh(const std::filesystem::path& file, MeshReport* report) {
  const MeshFormat fmt = mesh_format(file);
  if (fmt == MeshFormat::kUnknown)
    throw mesh_read_error(file, "unknown extension '" + file.extension().string() + "'");
  if (const std::string why = open_problem(file); !why.empty()) throw mesh_read_error(file, why);

  std::vector<Point> pts;
  std::vector<Polygon> polys;
  bool ok = false;
  try {
    std::ifstream in(file, std::ios::binary);
    const auto np = CGAL::parameters::verbose(false);
    switch (fmt) {
      case MeshFormat::kOff:
        ok = CGAL::IO::read_OFF(in, pts, polys, np);
        break;
      case MeshFormat::kObj:
        ok = CGAL::IO::read_OBJ(in, pts, polys, np);
        break;
      case MeshFormat::kPly:
        ok = CGAL::IO::read_PLY(in, pts, polys, np);
        break;
      case MeshFormat::kStl:
        ok = CGAL::IO::read_STL(in, pts, polys, np);
        break;
      case MeshFormat::kUnknown:
        break;
    }
  } catch (const std::exception& e) {
    throw mesh_read_error(
        file, std::string("the ") + format_name(fmt) + " parser failed (" + e.what() + ")");
  }
  if (!ok) throw mesh_read_error(file, std::string("not a valid ") + format_name(fmt) + " file");
  if (pts.empty() || polys.empty())
    throw mesh_read_error(file, "the file has " + std::to_string(pts.size()) + " vertices and " +
                                    std::to_string(polys.size()) + " faces");

  MeshReport local;
  MeshReport& r = report != nullptr ? *report : local;
  r = MeshReport{};
  r.source = file.string();
  try {
    return repair_soup(std::move(pts), std::move(polys), r);
  } catch (const InputError& e) {
    throw mesh_read_error(file, e.what());
  }
}

void save_mesh(const std::filesystem::path& file, const SurfaceMesh& mesh) {
  const MeshFormat fmt = mesh_format(file);
  if (fmt == MeshFormat::kUnknown)
    throw mesh_write_error(file, "unknown extension '" + file.extension().string() + "'");
  std::vector<Point> pts;
  pts.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) pts.emplace_back(v.x(), v.y(), v.z());
  std::vector<Polygon> polys;
  polys.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Polygon poly;
    for (const int v : mesh.faces[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= pts.size())
        throw mesh_write_error(file, "face " + std::to_string(f) + " refers to vertex " +
                                         std::to_string(v) + " of " + std::to_string(pts.size()));
      poly.push_back(static_cast<std::size_t>(v));
    }
    polys.push_back(std::move(poly));
  }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw mesh_write_error(file, "cannot open the file for writing");
  CGAL::IO::set_mode(out, CGAL::IO::ASCII);
  const auto np = CGAL::parameters::stream_precision(17);
  bool ok = false;
  switch (fmt) {
    case MeshFormat::kOff:
      ok = CGAL::IO::write_OFF(out, pts, polys, np);
      break;
    case MeshFormat::kObj:
      ok = CGAL::IO::write_OBJ(out, pts, polys, np);
      break;
    case MeshFormat::kPly:
      ok = CGAL::IO::write_PLY(out, pts, polys, np);
      break;
    case MeshFormat::kStl:
      ok = CGAL::IO::write_STL(out, pts, polys, np);
      break;
    case MeshFormat::kUnknown:
      break;
  }
  out.flush();
  if (!ok || !out) throw mesh_write_error(file, "writing failed");
}

namespace {

PointCloud read_xyz(const std::filesystem::path& file) {
  std::ifstream in(file);
  PointCloud cloud;
  std::vector<Vec3>& points = cloud.points;
  bool all_normals = true;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> values;
    const char* p = line.data() + first;
    const char* end = line.data() + line.size();
    bool bad = false;
    while (p < end) {
      double x = 0.0;
      const auto res = std::from_chars(p, end, x);
      if (res.ec != std::errc() || !std::isfinite(x)) {
        bad = true;
        break;
      }
      values.push_back(x);
      p = res.ptr;
      while (p < end && (*p == ' ' || *p == '\t' || *p == ',')) ++p;
    }
    if (bad || (values.size() != 3 && values.size() != 6))
      throw cloud_read_error(file, "line " + std::to_string(line_no) + " is '" + line +
                                       "', not 3 or 6 finite numbers");
    points.emplace_back(values[0], values[1], values[2]);
    all_normals = all_normals && values.size() == 6;
    if (all_normals) {
      const Vec3 n(values[3], values[4], values[5]);
      cloud.normals.push_back(n.squaredNorm() > 0.0 ? Vec3(n.normalized()) : Vec3::Zero());
    }
  }
  if (!all_normals) cloud.normals.clear();
  return cloud;
}

}  // namespace

std::vector<Vec3> load_point_cloud(const std::filesystem::path& file) {
  return load_point_cloud_with_normals(file).points;
}

PointCloud load_point_cloud_with_normals(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".xyz" && ext != ".ply")
    throw cloud_read_error(file, "unknown extension '" + file.extension().string() + "'");
  if (const std::string why = open_problem(file); !why.empty()) throw cloud_read_error(file, why);
  PointCloud cloud;
  std::vector<Vec3>& points = cloud.points;
  if (ext == ".xyz") {
    cloud = read_xyz(file);
  } else {
    std::vector<Point> pts;
    std::vector<Polygon> polys;  // faces, if any, are ignored
    bool ok = false;
    try {
      std::ifstream in(file, std::ios::binary);
      ok = CGAL::IO::read_PLY(in, pts, polys, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      throw cloud_read_error(file, std::string("the PLY parser failed (") + e.what() + ")");
    }
    if (!ok) throw cloud_read_error(file, "not a valid PLY file");
    for (const Point& p : pts) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        throw cloud_read_error(file, "a vertex has a non-finite coordinate");
      points.push_back(to_vec(p));
    }
  }
  if (points.empty()) throw cloud_read_error(file, "the file has no points");
  return cloud;
}

}  // namespace uavinspect
