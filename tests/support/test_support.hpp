#pragma once
/// @file test_support.hpp Helpers every test file may use: the message of an InputError, scratch
/// folders under the build tree, small file I/O, and the paper scenario with a shorter run.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "files.hpp"
#include "uavinspect/base/types.hpp"
#include "uavinspect/config/config.hpp"

namespace uavinspect::test {

namespace fs = std::filesystem;

/// The message of the InputError `f` throws ("" plus a test failure if it throws nothing).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

/// A fresh, empty folder `group/name` under the build tree for one test's files.
inline fs::path scratch_dir(const std::string& group, const std::string& name) {
  const fs::path dir = fs::path(UAVINSPECT_BINARY_DIR) / group / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Exact equality of two vectors, coordinate by coordinate.
inline void expect_vec_eq(const Vec3& a, const Vec3& b, const std::string& what) {
  EXPECT_EQ(a.x(), b.x()) << what;
  EXPECT_EQ(a.y(), b.y()) << what;
  EXPECT_EQ(a.z(), b.z()) << what;
}

/// The paper's scenario (the embedded default: stand-in, Section VI-B starts) with `law`, a run
/// of `time_limit` simulated seconds and step `dt` [s].
inline ScenarioConfig paper_scenario(double time_limit, LawVariant law, double dt = 0.01) {
  ScenarioConfig c = default_scenario();
  c.law = law;
  c.time_limit = time_limit;
  c.dt = dt;
  return c;
}

}  // namespace uavinspect::test
