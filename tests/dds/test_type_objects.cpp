// The generated type objects (idl/register_once.cmake): registered with Fast DDS's
// TypeObjectFactory as fastddsgen intends, by the first constructed sample, and no longer again by
// every later one (the figure is bench/bench_messages.cpp's).
#include <fastrtps/types/TypeObjectFactory.h>
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "uavinspect_msgs.h"

namespace {

using eprosima::fastrtps::types::TypeObjectFactory;

TEST(TypeObjects, EveryTopicTypeIsRegisteredOnceASampleWasConstructed) {
  const uavinspect::msgs::Heartbeat first;  // the first construction in this process registers
  (void)first;
  TypeObjectFactory* f = TypeObjectFactory::get_instance();
  for (const std::string name :
       {"uavinspect::msgs::MeasuredState", "uavinspect::msgs::Command",
        "uavinspect::msgs::PositionSample", "uavinspect::msgs::BitsetSample",
        "uavinspect::msgs::PositionQuery", "uavinspect::msgs::PositionReply",
        "uavinspect::msgs::AgentStatus", "uavinspect::msgs::MissionStatus",
        "uavinspect::msgs::Heartbeat", "uavinspect::msgs::GroundTruth",
        "uavinspect::msgs::Clock"}) {
    // Complete and minimal, as the generated registration adds both.
    EXPECT_NE(f->get_type_object(name, true), nullptr) << name;
    EXPECT_NE(f->get_type_object(name, false), nullptr) << name;
    EXPECT_NE(f->get_type_identifier(name, true), nullptr) << name;
  }
}

TEST(TypeObjects, SamplesConstructedOnManyThreadsAtOnceAreDefaultInitialised) {
  // The once-guard is std::call_once: threads constructing their first samples together wait for
  // one registration and then go on; each sample is what the IDL's defaults say.
  std::vector<std::thread> threads;
  std::vector<int> ok(8, 0);
  for (std::size_t k = 0; k < ok.size(); ++k) {
    threads.emplace_back([&ok, k] {
      for (int i = 0; i < 1000; ++i) {
        const uavinspect::msgs::PositionSample s;
        if (s.sender() != 0 || s.step() != 0 || s.px() != 0.0) return;
      }
      ok[k] = 1;
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t k = 0; k < ok.size(); ++k) EXPECT_EQ(ok[k], 1) << "thread " << k;
  EXPECT_NE(
      TypeObjectFactory::get_instance()->get_type_object("uavinspect::msgs::PositionSample", true),
      nullptr);
}

}  // namespace
