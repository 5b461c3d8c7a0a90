// The plausibility checks an agent applies to its peers' samples (agent_node/plausibility.hpp):
// forged positions, bitsets and states are rejected and counted per sender; honest ones, from
// whole in-process runs of both laws, never are.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_support.hpp"
#include "uavinspect/agent_node/plausibility.hpp"
#include "uavinspect/mission/mission.hpp"

namespace uavinspect {
namespace {

using agent::Plausibility;

std::shared_ptr<const Scenario> paper_world() {
  static const auto w = Scenario::build(test::paper_scenario(5.0, LawVariant::kComplete));
  return w;
}

PositionMsg pos(int sender, std::int64_t step, const Vec3& p, double dt = 0.01) {
  return PositionMsg{sender, step, static_cast<double>(std::max<std::int64_t>(step, 0)) * dt, p};
}

/// This agent's clock far ahead of every sample, so that only the jump and range checks apply.
constexpr std::int64_t kLateClock = 1'000'000;

bool accept(Plausibility& p, const PositionMsg& m, std::int64_t latest_step = kLateClock,
            bool realtime = false) {
  return p.accept_position(m, latest_step, realtime);
}

BitsetMsg bitset(const Scenario& w, int sender, std::int64_t step,
                 const std::vector<std::size_t>& targets) {
  InspectionBits bits(w.targets.size());
  for (std::size_t l : targets) bits.mark(l);
  BitsetMsg b;
  b.sender = sender;
  b.step = step;
  b.t = static_cast<double>(step) * w.config.dt;
  b.words = bits.words();
  b.count = static_cast<std::uint32_t>(bits.count());
  return b;
}

// The target farthest from every start (no UAV can have come near it in the first steps).
std::size_t far_target(const Scenario& w) {
  std::size_t best = 0;
  double best_d = -1.0;
  for (std::size_t l = 0; l < w.projected.size(); ++l) {
    double d = std::numeric_limits<double>::infinity();
    for (const Vec3& s : w.starts) d = std::min(d, (w.projected[l] - s).norm());
    if (d > best_d) {
      best_d = d;
      best = l;
    }
  }
  return best;
}

TEST(Plausibility, PositionsWithinTheSpeedLimitPassAndATeleportIsRejectedAndCounted) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  // v_lim = 3 v_max = 45 m/s: 0.45 m per 0.01 s step.
  ASSERT_DOUBLE_EQ(p.speed_limit(), 45.0);
  const Vec3 s = w->starts[2];
  const Vec3 dir = Vec3(1, 2, 2) / 3.0;   // unit
  EXPECT_TRUE(accept(p, pos(2, -1, s)));  // the announcement: the start itself
  EXPECT_TRUE(accept(p, pos(2, 0, s)));
  EXPECT_TRUE(accept(p, pos(2, 1, s + 0.449 * dir)));
  // 10 m in one step: a teleport.
  EXPECT_FALSE(accept(p, pos(2, 2, s + 10.0 * dir)));
  // The reference stays the last accepted sample: the honest next one passes.
  EXPECT_TRUE(accept(p, pos(2, 2, s + 0.898 * dir)));
  // Just over the limit from it.
  EXPECT_FALSE(accept(p, pos(2, 3, s + (0.898 + 0.4501) * dir)));
  ASSERT_EQ(p.rejections().size(), 1u);
  EXPECT_EQ(p.rejections().at(2).positions_jump, 2);
  EXPECT_EQ(p.total(), 2);
}

TEST(Plausibility, TheFirstReferenceIsTheStartSoAForgerCannotSeedAHistory) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  // UAV 3's first sample seen is of step 100 (1 s): it may be at most 45 m from its start.
  const Vec3 s = w->starts[3];
  EXPECT_FALSE(accept(p, pos(3, 100, s + Vec3(45.1, 0, 0))));
  EXPECT_TRUE(accept(p, pos(3, 100, s + Vec3(44.9, 0, 0))));
  // The world's start positions decide, not the first sample that arrives.
  EXPECT_FALSE(accept(p, pos(4, -1, w->starts[4] + Vec3(0, 0, 0.01))));
  EXPECT_EQ(p.rejections().at(3).positions_jump, 1);
  EXPECT_EQ(p.rejections().at(4).positions_jump, 1);
}

TEST(Plausibility, APositionStampedAheadOfThisAgentsClockIsRefusedAndSeedsNoReference) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  // The attack that needs the lead check: before the agents start, a forger stamps a point 10 m
  // from UAV 2's start with step 40 (0.4 s: 18 m of reach at 45 m/s). Were it accepted, it would
  // become the reference, and the honest samples of steps 0, 1, ... would be judged by it.
  const Vec3 s = w->starts[2];
  const Vec3 c = s + Vec3(6.0, 8.0, 0.0);
  EXPECT_FALSE(accept(p, pos(2, 40, c), -1));
  EXPECT_EQ(p.rejections().at(2).positions_invalid, 1);
  // Lock-step: up to two steps ahead of the newest state (none yet, -1, counts as step 0) pass.
  EXPECT_TRUE(accept(p, pos(2, 0, s), -1));
  EXPECT_TRUE(accept(p, pos(2, 2, s), -1));
  EXPECT_FALSE(accept(p, pos(2, 3, s), -1));
  EXPECT_TRUE(accept(p, pos(2, 3, s), 1));
  // Real time: up to lead_s = 1 s (100 steps) ahead.
  EXPECT_TRUE(accept(p, pos(2, 100, s), 0, true));
  EXPECT_FALSE(accept(p, pos(2, 102, s), 0, true));
  EXPECT_EQ(p.rejections().at(2).positions_invalid, 3);
  EXPECT_EQ(p.rejections().at(2).positions_jump, 0);
}

TEST(Plausibility, OfTwoSamplesOfOneStepOnlyTheFirstPassesUnlessEqual) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  const Vec3 s = w->starts[1];
  EXPECT_TRUE(accept(p, pos(1, 1, s + Vec3(0.1, 0, 0))));
  EXPECT_TRUE(accept(p, pos(1, 1, s + Vec3(0.1, 0, 0))));   // a duplicate
  EXPECT_FALSE(accept(p, pos(1, 1, s + Vec3(0.2, 0, 0))));  // a second version
  // A late sample of an older step is checked against the newest (0.45 m per step of distance).
  EXPECT_TRUE(accept(p, pos(1, 3, s + Vec3(0.5, 0, 0))));
  EXPECT_TRUE(accept(p, pos(1, 2, s + Vec3(0.3, 0, 0))));
  EXPECT_EQ(p.rejections().at(1).positions_jump, 1);
}

TEST(Plausibility, NanOutOfRangeOrMistimedPositionsAreInvalid) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(accept(p, pos(1, 5, Vec3(nan, 0, 0))));
  EXPECT_FALSE(accept(p, pos(1, 5, Vec3(1e9, 0, 0))));
  PositionMsg late = pos(1, 5, w->starts[1]);
  late.t = 0.5;  // step 5 is t = 0.05 s
  EXPECT_FALSE(accept(p, late));
  EXPECT_FALSE(accept(p, pos(1, -2, w->starts[1])));
  EXPECT_EQ(p.rejections().at(1).positions_invalid, 4);
  EXPECT_EQ(p.rejections().at(1).positions_jump, 0);
  // Own samples and senders outside the team are not the checks' business (not counted).
  EXPECT_FALSE(accept(p, pos(0, 5, w->starts[0])));
  EXPECT_FALSE(accept(p, pos(7, 5, w->starts[0])));
  EXPECT_EQ(p.total(), 4);
}

TEST(Plausibility, AForgedAllInspectedBitsetIsRejectedAndAnExplainedOnePasses) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  std::vector<std::size_t> all(w->targets.size());
  for (std::size_t l = 0; l < all.size(); ++l) all[l] = l;
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 1, 10, all), 10, false));
  EXPECT_EQ(p.rejections().at(1).bitsets_unexplained, 1);

  // UAV 2 flies at 15 m/s straight to a target through accepted positions while the others
  // (and this agent) hover at their starts; once UAV 2 is within r the target is explained, and
  // a bitset of any sender claiming it passes.
  const std::size_t l = far_target(*w);
  const Vec3 a = w->starts[2], q = w->projected[l];
  const double r = w->inspection_radius;
  const double d = (q - a).norm();
  const auto steps = static_cast<std::int64_t>(std::ceil((d - 0.5 * r) / 0.15));
  for (std::int64_t k = 1; k <= steps; ++k) {
    const double f = std::min(1.0, 0.15 * static_cast<double>(k) / d);
    ASSERT_TRUE(accept(p, pos(2, k, a + f * (q - a)))) << k;
    for (int j : {1, 3, 4}) ASSERT_TRUE(accept(p, pos(j, k, w->starts[j])));
    p.own_position(k, w->starts[0]);
  }
  EXPECT_TRUE(p.accept_bitset(bitset(*w, 3, steps, {l}), steps, false));
  // A target nobody came near is still rejected, alone or with the explained one.
  std::size_t other = l;
  double gap = 0.0;
  for (std::size_t m = 0; m < w->projected.size(); ++m) {
    const Vec3& x = w->projected[m];
    const double s_along = std::clamp((x - a).dot(q - a) / (d * d), 0.0, 1.0);
    double g = (x - (a + s_along * (q - a))).norm();
    for (const Vec3& st : w->starts) g = std::min(g, (x - st).norm());
    if (g > gap) {
      gap = g;
      other = m;
    }
  }
  ASSERT_GT(gap, r + 1.0);
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 3, steps, {other}), steps, false));
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 3, steps, {l, other}), steps, false));
  EXPECT_EQ(p.rejections().at(3).bitsets_unexplained, 2);
}

TEST(Plausibility, AClaimOnlyWithinReachIsHeldUntilTheAgentStepsAndThenJudgedAgain) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  // Nothing but the starts is known: target l can be claimed once some UAV could have reached
  // it, v_lim T + r from its start; T is the bitset's time, capped at ours plus two steps.
  const std::size_t l = far_target(*w);
  double d = std::numeric_limits<double>::infinity();
  for (const Vec3& s : w->starts) d = std::min(d, (w->projected[l] - s).norm());
  const double reach_t = (d - w->inspection_radius) / p.speed_limit();
  const auto k = static_cast<std::int64_t>(std::ceil(reach_t / w->config.dt)) + 1;
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 1, k - 3, {l}), k, false));  // too early
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 1, k, {l}), k - 5, false));  // claims our future
  EXPECT_EQ(p.rejections().at(1).bitsets_unexplained, 2);
  // Reachable, not explained: held, not rejected, and not handed out before its step is past.
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 1, k, {l}), k, false));
  EXPECT_TRUE(p.release(k, false).empty());
  // Nothing newer is known of anybody: the balls still hold it, so it passes.
  const std::vector<BitsetMsg> out = p.release(k + 1, false);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].sender, 1);
  EXPECT_EQ(p.rejections().at(1).bitsets_unexplained, 2);
}

TEST(Plausibility, AHeldClaimIsRejectedOnceThePositionsOfItsStepShowNobodyWasThere) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  const double r = w->inspection_radius;
  // A target far from the other UAVs; UAV 1 flies at 15 m/s straight towards it and stops at
  // r + 0.2 m, the others hover at their starts.
  std::size_t l = w->projected.size();
  for (std::size_t m = 0; m < w->projected.size() && l == w->projected.size(); ++m) {
    bool far = true;
    for (int j : {0, 2, 3, 4}) far = far && (w->projected[m] - w->starts[j]).norm() > r + 2.0;
    if (far) l = m;
  }
  ASSERT_LT(l, w->projected.size());
  const Vec3 q = w->projected[l], a = w->starts[1];
  const Vec3 stop = q + (r + 0.2) * (a - q).normalized();
  const auto k = static_cast<std::int64_t>(std::ceil((stop - a).norm() / 0.15)) + 1;
  for (std::int64_t s = 0; s < k; ++s) {
    const double f = std::min(1.0, 0.15 * static_cast<double>(s) / (stop - a).norm());
    ASSERT_TRUE(accept(p, pos(1, s, a + f * (stop - a)))) << s;
    for (int j : {2, 3, 4}) ASSERT_TRUE(accept(p, pos(j, s, w->starts[j])));
    p.own_position(s, w->starts[0]);
  }
  // Claimed at step k, when UAV 1's newest known position (step k - 1) is within v_lim dt + r:
  // held, nothing counted yet.
  EXPECT_FALSE(p.accept_bitset(bitset(*w, 1, k, {l}), k, false));
  EXPECT_EQ(p.total(), 0);
  // UAV 1's position of step k: still r + 0.2 m away, so it did not inspect l.
  ASSERT_TRUE(accept(p, pos(1, k, stop)));
  EXPECT_TRUE(p.release(k + 1, false).empty());
  EXPECT_EQ(p.rejections().at(1).bitsets_unexplained, 1);
}

TEST(Plausibility, MalformedBitsetsAreRejected) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  BitsetMsg b = bitset(*w, 1, 3, {});
  b.count = 1;  // claims one, holds none
  EXPECT_FALSE(p.accept_bitset(b, 3, false));
  b = bitset(*w, 1, 3, {});
  b.words.push_back(0);  // one word too many
  EXPECT_FALSE(p.accept_bitset(b, 3, false));
  b = bitset(*w, 1, 3, {});
  b.words.back() |= std::uint64_t{1} << 63;  // a bit beyond the 132 targets
  b.count = 1;
  EXPECT_FALSE(p.accept_bitset(b, 3, false));
  b = bitset(*w, 1, 3, {});
  b.t = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.accept_bitset(b, 3, false));
  EXPECT_EQ(p.rejections().at(1).bitsets_malformed, 4);
  EXPECT_TRUE(p.accept_bitset(bitset(*w, 1, 3, {}), 3, false));
}

TEST(Plausibility, StatesWithNanOrAWrongAliveMaskAreRejectedAsTheWorlds) {
  const auto w = paper_world();
  Plausibility p(w, 0);
  runtime::StateMsg s;
  s.uav = 0;
  s.step = 4;
  s.t = 0.04;
  s.s.p = w->starts[0];
  s.alive.assign(5, 1);
  EXPECT_TRUE(p.accept_state(s));
  runtime::StateMsg bad = s;
  bad.s.v.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.accept_state(bad));
  bad = s;
  bad.alive.assign(4, 1);
  EXPECT_FALSE(p.accept_state(bad));
  bad = s;
  bad.step = -3;
  EXPECT_FALSE(p.accept_state(bad));
  EXPECT_EQ(p.rejections().at(runtime::kWorldSender).states_invalid, 3);
}

// Honest samples are never rejected: whole in-process runs (every agent's checks on every
// sample of every step) of the paper scenario under both laws reject nothing, so the results are
// the ones without the checks (the byte-identity references of the six paper configurations are
// compared by hand, docs/security.md).
TEST(Plausibility, HonestInProcessRunsOfBothLawsRejectNothing) {
  for (const LawVariant law : {LawVariant::kComplete, LawVariant::kPaperNormalised}) {
    const auto w = Scenario::build(test::paper_scenario(20.0, law));
    const InProcessRun run = run_in_process(w);
    ASSERT_EQ(run.rejected.size(), 5u);
    for (std::size_t i = 0; i < run.rejected.size(); ++i) {
      EXPECT_EQ(run.rejected[i], 0) << "agent " << i << " law " << static_cast<int>(law);
    }
    EXPECT_GT(run.result.steps, 0);
  }
}

}  // namespace
}  // namespace uavinspect
