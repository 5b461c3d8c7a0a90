// The centralised-tour baseline's size limit: the
// FILE: KEY: value: expected form of docs/config.md, with advice that fits the object's kind.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {

using test::error_of;

TEST(TourLimit, TooManyReachableTargetsNameTheFileTheLawAndAFittingRemedy) {
  ScenarioConfig c = parse_config("control: {law: centralised-tour}", "tour.yaml");
  check_tour_size(c, 3000, 3000);  // at the limit: accepted
  EXPECT_EQ(error_of([&] { check_tour_size(c, 3001, 3000); }),
            "tour.yaml: control.law: value 'centralised-tour': expected at most 3000 reachable "
            "targets for the centralised tour baseline (it keeps an n x n table of path "
            "lengths); this object has 3001. Use control.law: complete, or a smaller object");
  c.object.kind = ObjectKind::kMesh;
  EXPECT_NE(error_of([&] { check_tour_size(c, 5000, 3000); }).find("a mesh with fewer faces"),
            std::string::npos);
  c.object.kind = ObjectKind::kPointCloud;
  EXPECT_NE(error_of([&] { check_tour_size(c, 5000, 3000); }).find("a lower object.max_points"),
            std::string::npos);
}

}  // namespace
}  // namespace uavinspect
