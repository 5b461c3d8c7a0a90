#include <gtest/gtest.h>

#include <random>

#include "uavinspect/paper/inspection.hpp"

namespace uavinspect {
namespace {

InspectionBits random_bits(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  InspectionBits b(n);
  for (std::size_t l = 0; l < n; ++l) {
    if (rng() & 1U) b.mark(l);
  }
  return b;
}

TEST(InspectionRule, PaperHalfSquareMeansSqrtTwoR) {
  // eq. (13): 1/2 |qbar - p|^2 <= r  <=>  |qbar - p| <= sqrt(2 r); r = 10 -> 4.4721 m.
  EXPECT_NEAR(inspection_distance(InspectionRule::kPaperHalfSquare, 10.0), std::sqrt(20.0), 1e-15);
  EXPECT_DOUBLE_EQ(inspection_distance(InspectionRule::kRadius, 10.0), 10.0);
}

TEST(InspectionRule, ThresholdsSeparateTheTwoReadings) {
  const std::vector<Vec3> q = {Vec3(0, 0, 0)};
  for (double d : {4.4, 4.5, 9.99, 10.01}) {
    const Vec3 p(d, 0, 0);
    InspectionBits half(1), radius(1);
    inspect_segment(q, p, p, inspection_distance(InspectionRule::kPaperHalfSquare, 10), half,
                    nullptr);
    inspect_segment(q, p, p, inspection_distance(InspectionRule::kRadius, 10), radius, nullptr);
    EXPECT_EQ(half.inspected(0), d <= std::sqrt(20.0)) << d;
    EXPECT_EQ(radius.inspected(0), d <= 10.0) << d;
  }
}

TEST(InspectionSegment, CatchesATargetThatPointChecksMiss) {
  // A UAV at 15 m/s with dt = 1 s jumps from x=-8 to x=+8 past a target 1 m off its path:
  // neither end point is within 2 m, the segment is.
  const std::vector<Vec3> q = {Vec3(0, 1, 0)};
  const Vec3 a(-8, 0, 0), b(8, 0, 0);
  InspectionBits point(1);
  inspect_segment(q, a, a, 2.0, point, nullptr);
  inspect_segment(q, b, b, 2.0, point, nullptr);
  EXPECT_FALSE(point.inspected(0));
  InspectionBits seg(1);
  std::vector<NewInspection> fresh;
  EXPECT_EQ(inspect_segment(q, a, b, 2.0, seg, &fresh), 1U);
  EXPECT_TRUE(seg.inspected(0));
  ASSERT_EQ(fresh.size(), 1U);
  // First contact where |(-8 + 16 s, -1)| = 2: 16 s - 8 = -sqrt(3).
  EXPECT_NEAR(fresh[0].s, (8.0 - std::sqrt(3.0)) / 16.0, 1e-12);
}

TEST(InspectionSegment, FirstContactEdgeCases) {
  const Vec3 q(0, 0, 0);
  EXPECT_EQ(first_contact(Vec3(1, 0, 0), Vec3(5, 0, 0), q, 2.0), 0.0);           // starts inside
  EXPECT_LT(first_contact(Vec3(3, 0, 0), Vec3(9, 0, 0), q, 2.0), 0.0);           // moves away
  EXPECT_LT(first_contact(Vec3(3, 0, 0), Vec3(3, 0, 0), q, 2.0), 0.0);           // still, outside
  EXPECT_LT(first_contact(Vec3(-5, 3, 0), Vec3(5, 3, 0), q, 2.0), 0.0);          // passes 3 m away
  EXPECT_NEAR(first_contact(Vec3(6, 0, 0), Vec3(2, 0, 0), q, 2.0), 1.0, 1e-15);  // touches at end
  EXPECT_LT(first_contact(Vec3(6, 0, 0), Vec3(3, 0, 0), q, 2.0), 0.0);           // stops short
}

TEST(InspectionBits, MergeIsCommutativeAssociativeIdempotent) {
  for (std::size_t n : {1U, 63U, 64U, 65U, 132U, 1000U}) {
    const InspectionBits a = random_bits(n, 1), b = random_bits(n, 2), c = random_bits(n, 3);
    InspectionBits ab = a;
    ab.merge(b);
    InspectionBits ba = b;
    ba.merge(a);
    EXPECT_EQ(ab, ba);
    InspectionBits ab_c = ab;
    ab_c.merge(c);
    InspectionBits bc = b;
    bc.merge(c);
    InspectionBits a_bc = a;
    a_bc.merge(bc);
    EXPECT_EQ(ab_c, a_bc);
    InspectionBits aa = a;
    EXPECT_EQ(aa.merge(a), 0U);
    EXPECT_EQ(aa, a);
    // Union semantics: inspected by either.
    for (std::size_t l = 0; l < n; ++l)
      EXPECT_EQ(ab.inspected(l), a.inspected(l) || b.inspected(l));
  }
}

TEST(InspectionBits, CountMergeReturnAndWeights) {
  InspectionBits a(132), b(132);
  a.mark(0);
  a.mark(131);
  b.mark(131);
  b.mark(64);
  EXPECT_EQ(a.count(), 2U);
  EXPECT_EQ(a.merge(b), 1U);
  EXPECT_EQ(a.count(), 3U);
  EXPECT_EQ(a.weight(64), 0.0);
  EXPECT_EQ(a.weight(1), 1.0);
  EXPECT_FALSE(a.mark(0));
  EXPECT_THROW(a.merge(InspectionBits(131)), std::invalid_argument);
}

TEST(InspectionBits, WordsRoundTripAndMalformedAreRejected) {
  const InspectionBits a = random_bits(132, 7);
  ASSERT_EQ(a.words().size(), 3U);
  EXPECT_EQ(InspectionBits::from_words(132, a.words()), a);
  const std::vector<std::uint64_t> too_few = {1, 2};
  EXPECT_THROW(InspectionBits::from_words(132, too_few), std::invalid_argument);
  const std::vector<std::uint64_t> stray = {0, 0, std::uint64_t{1} << 5};  // bit 133
  EXPECT_THROW(InspectionBits::from_words(132, stray), std::invalid_argument);
  const std::vector<std::uint64_t> last = {0, 0, std::uint64_t{1} << 3};  // bit 131 is fine
  EXPECT_TRUE(InspectionBits::from_words(132, last).inspected(131));
}

TEST(FacetStatus, NeedsAllThreeVerticesAndTheCentre) {
  InspectionBits b(10);
  const std::array<int, 4> f = {1, 2, 3, 9};
  for (int t : {1, 2, 3}) b.mark(static_cast<std::size_t>(t));
  EXPECT_FALSE(facet_inspected(f, b));
  b.mark(9);
  EXPECT_TRUE(facet_inspected(f, b));
}

}  // namespace
}  // namespace uavinspect
