#pragma once
/// @file viewer.hpp uavinspect-view: one self-contained HTML page (no server, no network) that
/// shows a results directory in 3D with a time slider (docs/viewer.md). The page's own HTML, CSS
/// and JavaScript (tools/viewer/web/) are compiled in; three.js is read from the installed
/// Debian package libjs-three at view time and inlined, with the run's data, into the page.
#include <filesystem>
#include <string>

#include "run_files.hpp"

namespace uavinspect::viewer {

namespace fs = std::filesystem;

/// Where Debian's libjs-three installs three.js (r111): build/three.min.js and
/// examples/js/controls/OrbitControls.js below it.
inline const fs::path kDefaultThreeDir = "/usr/share/javascript/three";

struct ViewOptions {
  fs::path run_dir;
  fs::path out;  ///< empty: RUN_DIR/view.html
  fs::path three_dir = kDefaultThreeDir;
};

/// The page's data (the `uavinspect-view/1` document, docs/viewer.md) for a results directory
/// read with runfiles::read_run; `summary` and `cells_series` are summary.json and
/// cells_series.json as parsed (the latter checked by read_cells_series).
std::string page_data_json(const runfiles::RunFiles& run, const nlohmann::json& summary,
                           const nlohmann::json& cells_series);

/// Reads cells_series.json of `dir` and checks it against the run (UAV count, row count, face
/// indices); throws InputError naming the file, the key and what was expected.
nlohmann::json read_cells_series(const fs::path& dir, int uav_count, std::size_t rows);

/// The whole page for `options.run_dir`. Throws InputError on a missing or malformed results
/// file or a missing three.js.
std::string viewer_html(const ViewOptions& options);

/// Writes viewer_html() to options.out (default RUN_DIR/view.html) and returns that path.
fs::path write_viewer(const ViewOptions& options);

/// The live page (docs/viewer.md, "Live"): the same page, whose data names the event stream
/// ORIGIN/events and whose Content-Security-Policy allows connections to `origin` only
/// ("http://127.0.0.1:PORT"). Throws InputError when three.js is missing.
std::string live_viewer_html(const std::string& title, const std::string& origin,
                             const fs::path& three_dir = kDefaultThreeDir);

/// The live stream's `init` event: the `uavinspect-view/1` document without "series" and
/// "cells": `meta` as page_data_json() writes it, the mesh and the targets (whose times and
/// inspectors the frames fill in).
std::string live_init_json(const nlohmann::json& meta, const runfiles::Mesh& mesh,
                           const std::vector<runfiles::Target>& targets);

}  // namespace uavinspect::viewer
