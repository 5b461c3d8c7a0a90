#pragma once
/// @file types.hpp Basic types shared by the whole core. Units: metres, seconds.
#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace uavinspect {

using Vec3 = Eigen::Vector3d;

/// Thrown for bad user input (config, mesh, point cloud, command line). The message names the
/// file, the key and the value, and says what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uavinspect
