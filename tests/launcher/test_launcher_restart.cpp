// The launcher's --restart policy (launcher/restart.hpp): which ended agent is started again,
// when, and how often.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>

#include "uavinspect/base/types.hpp"
#include "uavinspect/launcher/restart.hpp"

namespace uavinspect::launcher {
namespace {

using Clock = Restarts::Clock;
using std::chrono::milliseconds;

// waitpid() statuses built the way the kernel encodes them (<sys/wait.h>'s macros decode them).
constexpr int kKilled = SIGKILL;  // terminated by signal 9
constexpr int exited(int code) { return code << 8; }

RestartPolicy on_failure(int limit, double delay_s) {
  RestartPolicy p;
  p.on_failure = true;
  p.limit = limit;
  p.delay_s = delay_s;
  return p;
}

TEST(LauncherRestart, StatusEncodingIsWhatWaitpidReports) {
  EXPECT_TRUE(WIFSIGNALED(kKilled));
  EXPECT_EQ(WTERMSIG(kKilled), SIGKILL);
  EXPECT_TRUE(WIFEXITED(exited(5)));
  EXPECT_EQ(WEXITSTATUS(exited(5)), 5);
}

TEST(LauncherRestart, KilledAgentRestartsAfterTheDelayOnceWithTheSameId) {
  Restarts r(on_failure(3, 4.0), 5);
  const auto t0 = Clock::now();
  EXPECT_NE(r.on_exit(2, kKilled, true, t0).find("agent 2 restarts with the same id in 4.0 s"),
            std::string::npos);
  EXPECT_TRUE(r.due(t0 + milliseconds(3999), true).empty());
  EXPECT_EQ(r.due(t0 + milliseconds(4000), true), std::vector<int>{2});
  EXPECT_TRUE(r.due(t0 + milliseconds(9000), true).empty());  // once
  EXPECT_EQ(r.count(2), 1);
  EXPECT_EQ(r.total(), 1);
}

TEST(LauncherRestart, NonZeroExitIsAFailureACleanExitIsNot) {
  Restarts r(on_failure(3, 0.0), 2);
  const auto t0 = Clock::now();
  EXPECT_EQ(r.on_exit(0, exited(0), true, t0), "");
  EXPECT_NE(r.on_exit(1, exited(5), true, t0), "");
  EXPECT_EQ(r.due(t0, true), std::vector<int>{1});
}

TEST(LauncherRestart, NeverPolicyAndAnEndedWorldRestartNothing) {
  const auto t0 = Clock::now();
  Restarts never(RestartPolicy{}, 3);
  EXPECT_EQ(never.on_exit(1, kKilled, true, t0), "");
  EXPECT_TRUE(never.due(t0 + std::chrono::hours(1), true).empty());
  Restarts r(on_failure(3, 1.0), 3);
  EXPECT_EQ(r.on_exit(1, kKilled, false, t0), "");  // the world ended first: nothing to rejoin
  EXPECT_NE(r.on_exit(2, kKilled, true, t0), "");
  EXPECT_TRUE(r.due(t0 + std::chrono::seconds(2), false).empty());  // ended while pending
  EXPECT_TRUE(r.due(t0 + std::chrono::seconds(3), true).empty());   // and dropped
  EXPECT_EQ(r.total(), 0);
}

TEST(LauncherRestart, TheLimitIsPerIdAndSaidWhenReached) {
  Restarts r(on_failure(2, 0.0), 2);
  auto t = Clock::now();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NE(
        r.on_exit(0, kKilled, true, t).find("restart " + std::to_string(k + 1) + " of at most 2"),
        std::string::npos);
    EXPECT_EQ(r.due(t, true), std::vector<int>{0});
    t += milliseconds(10);
  }
  EXPECT_EQ(r.on_exit(0, kKilled, true, t),
            "agent 0 is not restarted: it was restarted 2 times (--restart-limit)");
  EXPECT_TRUE(r.due(t, true).empty());
  EXPECT_NE(r.on_exit(1, kKilled, true, t), "");  // the other id has its own count
  EXPECT_EQ(r.due(t, true), std::vector<int>{1});
  EXPECT_EQ(r.count(0), 2);
  EXPECT_EQ(r.count(1), 1);
}

TEST(LauncherRestart, BadPolicyValuesAreInputErrorsNamingTheOption) {
  EXPECT_TRUE(parse_restart_mode("on-failure"));
  EXPECT_FALSE(parse_restart_mode("never"));
  try {
    parse_restart_mode("always");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--restart: value 'always': expected never or on-failure");
  }
  EXPECT_THROW(check_restart_policy(on_failure(-1, 4.0)), InputError);
  EXPECT_THROW(check_restart_policy(on_failure(3, -1.0)), InputError);
  EXPECT_THROW(check_restart_policy(on_failure(3, std::nan(""))), InputError);
  EXPECT_NO_THROW(check_restart_policy(on_failure(0, 0.0)));
}

}  // namespace
}  // namespace uavinspect::launcher
