// The radius rule's inspections re-checked under the camera model (issue 15, point 4).
#include "camera_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect::tools {
namespace {

Vec3 vec(const runfiles::P3& p) { return {p[0], p[1], p[2]}; }

/// How many of the checks a view passed (the "nearest miss" order).
int progress(ViewVerdict v) {
  switch (v) {
    case ViewVerdict::kTooNear:
    case ViewVerdict::kTooFar:
      return 0;
    case ViewVerdict::kBehind:
      return 1;
    case ViewVerdict::kGrazing:
      return 2;
    case ViewVerdict::kOutsideFov:
      return 3;
    case ViewVerdict::kOccluded:
      return 4;
    case ViewVerdict::kSeen:
      return 5;
  }
  return 0;
}

SurfaceMesh mesh_of(const runfiles::Mesh& m) {
  SurfaceMesh out;
  for (const auto& v : m.vertices) out.vertices.push_back(vec(v));
  for (const auto& f : m.faces) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {  // a fan (object.off has triangles)
      out.faces.push_back(
          {static_cast<int>(f[0]), static_cast<int>(f[k]), static_cast<int>(f[k + 1])});
    }
  }
  return out;
}

/// Row values of one UAV (`rows`: its p or v column of timeseries.csv) at time t, linear
/// between the recorded rows, held beyond the first and the last.
Vec3 at_time(const runfiles::Series& s, const std::vector<runfiles::P3>& rows, double t) {
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  if (it == s.t.begin()) return vec(rows.front());
  if (it == s.t.end()) return vec(rows.back());
  const auto j = static_cast<std::size_t>(it - s.t.begin());
  const double a = (t - s.t[j - 1]) / (s.t[j] - s.t[j - 1]);
  return (1.0 - a) * vec(rows[j - 1]) + a * vec(rows[j]);
}

/// The recorded row nearest to time t.
std::size_t nearest_row(const runfiles::Series& s, double t) {
  const auto it = std::lower_bound(s.t.begin(), s.t.end(), t);
  if (it == s.t.end()) return s.t.size() - 1;
  const auto j = static_cast<std::size_t>(it - s.t.begin());
  return (j > 0 && t - s.t[j - 1] < s.t[j] - t) ? j - 1 : j;
}

/// The camera's pose for UAV i at p flying at v, looking for q (none: pointed at q); `row` is
/// the recorded row for CameraYaw::kRecorded.
std::optional<CameraPose> pose_for(const CameraModel& m, CameraYaw yaw, const runfiles::Series& s,
                                   std::size_t i, std::size_t row, const Vec3& p, const Vec3& v,
                                   const Vec3& q) {
  if (yaw == CameraYaw::kRecorded) return CameraPose{s.yaw[i][row], s.pitch[i][row]};
  if (yaw == CameraYaw::kFree || std::hypot(v.x(), v.y()) < 0.1) return std::nullopt;
  // The gimbal pitches towards q within its range.
  return CameraPose{std::atan2(v.y(), v.x()), pose_towards(m, p, q, 0.0).pitch};
}

std::string share(std::size_t n, std::size_t of) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%zu (%.1f %%)", n, of ? 100.0 * double(n) / double(of) : 0.0);
  return buf;
}

std::string reasons(const std::array<std::size_t, kViewVerdicts>& r) {
  std::string out;
  for (int v = 1; v < kViewVerdicts; ++v) {
    if (r[static_cast<std::size_t>(v)] == 0) continue;
    out += (out.empty() ? "" : ", ") + std::string(to_string(static_cast<ViewVerdict>(v))) + " " +
           std::to_string(r[static_cast<std::size_t>(v)]);
  }
  return out.empty() ? "—" : out;
}

}  // namespace

CameraCheck camera_check(const runfiles::RunFiles& run, const CameraModel& model,
                         std::size_t stride, CameraYaw yaw) {
  validate(model);
  if (stride == 0) throw InputError("camera check: stride = 0: expected an integer >= 1");
  const runfiles::Series& s = run.series;
  if (yaw == CameraYaw::kRecorded && s.yaw.size() != s.p.size()) {
    throw InputError(run.dir.string() +
                     ": --yaw recorded: expected a run of inspection.rule camera (timeseries.csv "
                     "with yaw<i>, pitch<i> columns; this run's rule is " +
                     run.summary.inspection_rule + ")");
  }
  const SurfaceDistance surface(mesh_of(run.mesh));
  CameraCheck c;
  c.targets = run.targets.size();
  c.rows = s.t.size();
  c.stride = stride;
  for (const runfiles::Target& target : run.targets) {
    if (target.time < 0.0 || target.by < 0 || target.by >= static_cast<int>(s.p.size())) continue;
    ++c.inspected;
    const Vec3 q = vec(target.q), n = vec(target.n).normalized();
    const auto by = static_cast<std::size_t>(target.by);
    const Vec3 p_then = at_time(s, s.p[by], target.time);
    const ViewVerdict first = check_view(model, p_then, q, n,
                                         pose_for(model, yaw, s, by, nearest_row(s, target.time),
                                                  p_then, at_time(s, s.v[by], target.time), q),
                                         &surface);
    ++c.at_inspection[static_cast<std::size_t>(first)];
    if (first == ViewVerdict::kSeen) continue;
    ViewVerdict best = first;
    for (std::size_t row = 0; row < s.t.size() && best != ViewVerdict::kSeen; row += stride) {
      for (std::size_t i = 0; i < s.p.size() && best != ViewVerdict::kSeen; ++i) {
        const Vec3 p = vec(s.p[i][row]);
        const ViewVerdict v = check_view(
            model, p, q, n, pose_for(model, yaw, s, i, row, p, vec(s.v[i][row]), q), &surface);
        if (progress(v) > progress(best)) best = v;
      }
    }
    if (best == ViewVerdict::kSeen) continue;
    ++c.never_seen;
    ++c.never_reason[static_cast<std::size_t>(best)];
  }
  return c;
}

std::string camera_check_header() {
  return "| run | targets | inspected (run's rule) | camera would not see it then | why | "
         "seen at no checked step | nearest miss |\n|---|---|---|---|---|---|---|\n";
}

std::string camera_check_row(const std::string& label, const CameraCheck& c) {
  const std::size_t missed = c.inspected - c.at_inspection[0];
  return "| " + label + " | " + std::to_string(c.targets) + " | " + std::to_string(c.inspected) +
         " | " + share(missed, c.inspected) + " | " + reasons(c.at_inspection) + " | " +
         share(c.never_seen, c.inspected) + " | " + reasons(c.never_reason) + " |\n";
}

}  // namespace uavinspect::tools
