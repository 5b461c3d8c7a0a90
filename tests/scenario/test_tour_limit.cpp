// The centralised-tour baseline's size limit: the
// FILE: KEY: value: expected form of docs/config.md, with advice that fits the object's kind.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "uavinspect/planning/tour.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {

using test::error_of;

TEST(TourLimit, TooManyReachableTargetsNameTheFileTheLawAndAFittingRemedy) {
  ScenarioConfig c = parse_config("control: {law: centralised-tour}", "tour.yaml");
  check_tour_size(c, 100000, 100000);  // at the limit: accepted
  EXPECT_EQ(error_of([&] { check_tour_size(c, 100001, 100000); }),
            "tour.yaml: control.law: value 'centralised-tour': expected at most 100000 reachable "
            "targets for the centralised tour baseline (its sparse planner is measured up to "
            "that size); this object has 100001. Use control.law: complete, or a smaller object");
  c.object.kind = ObjectKind::kMesh;
  EXPECT_NE(error_of([&] { check_tour_size(c, 150000, 100000); }).find("a mesh with fewer faces"),
            std::string::npos);
  c.object.kind = ObjectKind::kPointCloud;
  EXPECT_NE(error_of([&] { check_tour_size(c, 150000, 100000); }).find("a lower object.max_points"),
            std::string::npos);
}

// The limit Scenario::build applies (TourOptions' default) is the sparse planner's, no longer the
// dense table's 3000, and the dense planner still takes the instances up to 3000.
TEST(TourLimit, TheDefaultLimitIsAHundredThousandReachableTargets) {
  EXPECT_EQ(TourOptions{}.max_targets, 100000U);
  EXPECT_EQ(TourOptions{}.dense_max_targets, 3000U);
  ScenarioConfig c = parse_config("control: {law: centralised-tour}", "tour.yaml");
  check_tour_size(c, 20000, TourOptions{}.max_targets);  // was rejected at 3000
}

}  // namespace
}  // namespace uavinspect
