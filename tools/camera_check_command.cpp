// `uavinspect camera-check` (alias uavinspect-camera-check): the inspections of results
// directories re-checked under the camera model (docs/results.md, "What a camera would have
// seen"); the work is in camera_check.cpp, this file is the command line.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "camera_check.hpp"
#include "commands.hpp"
#include "run_files.hpp"

namespace uavinspect::tools {

process::Command camera_check_command() {
  return {
      "camera-check", "uavinspect-camera-check",
      "re-checks the inspections of results directories under a camera model (range band, "
      "incidence angle, line of sight; the camera pointed at each target within the gimbal's "
      "pitch range) and prints a "
      "Markdown table",
      [](CLI::App& app) -> std::function<int()> {
        struct Args {
          std::vector<std::string> dirs, labels;
          CameraModel m;
          std::size_t stride = 10;
          std::string yaw = "free";
        };
        auto a = std::make_shared<Args>();
        app.add_option("run_dirs", a->dirs, "results directories (uavinspect sim/run --out)")
            ->required();
        app.add_option("--label", a->labels, "one label per directory (default: its path)");
        app.add_option("--stride", a->stride,
                       "check every n-th recorded step for 'seen at no checked step'")
            ->capture_default_str()
            ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}));
        app.add_option(
               "--yaw", a->yaw,
               "free: the camera is pointed at each target; velocity: it looks along "
               "the UAV's horizontal velocity (gimbal pitch within its range), so the horizontal "
               "field of view applies; recorded: the heading and gimbal pitch a "
               "camera-rule run flew")
            ->capture_default_str()
            ->check(CLI::IsMember({"free", "velocity", "recorded"}));
        app.add_option("--d-min", a->m.d_min, "nearest usable distance to q [m]")
            ->capture_default_str();
        app.add_option("--d-max", a->m.d_max, "farthest usable distance to q [m]")
            ->capture_default_str();
        app.add_option("--max-incidence", a->m.max_incidence_deg,
                       "largest angle between view ray and surface normal [deg]")
            ->capture_default_str();
        app.add_option("--tolerance", a->m.occlusion_tolerance,
                       "the line of sight is checked up to this short of q [m]")
            ->capture_default_str();
        return [a] {
          return report_errors("uavinspect-camera-check", [&] {
            if (!a->labels.empty() && a->labels.size() != a->dirs.size()) {
              throw InputError("--label: " + std::to_string(a->labels.size()) +
                               " labels: expected one per directory (" +
                               std::to_string(a->dirs.size()) + ")");
            }
            validate(a->m);
            std::cout << camera_check_header();
            for (std::size_t k = 0; k < a->dirs.size(); ++k) {
              const runfiles::RunFiles run = runfiles::read_run(a->dirs[k]);
              const CameraCheck c = camera_check(run, a->m, a->stride,
                                                 a->yaw == "velocity"   ? CameraYaw::kVelocity
                                                 : a->yaw == "recorded" ? CameraYaw::kRecorded
                                                                        : CameraYaw::kFree);
              std::cout << camera_check_row(a->labels.empty() ? a->dirs[k] : a->labels[k], c)
                        << std::flush;
            }
            return 0;
          });
        };
      }};
}

}  // namespace uavinspect::tools
