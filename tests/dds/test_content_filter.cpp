// The project's content filters (dds/src/content_filter.cpp) on serialized samples: each of the
// four expressions the runtime uses passes exactly the samples its SQL reading says (computed on
// the struct here), parameters change at run time, and what the factory does not know is refused
// with the old filter kept.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <limits>
#include <string>
#include <vector>

#include "uavinspect/dds/content_filter.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect_msgsPubSubTypes.h"

namespace uavinspect::runtime {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;

// Owns the strings the parameter sequence points to.
struct Params {
  explicit Params(std::vector<std::string> values) : strings(std::move(values)) {
    seq.length(static_cast<dds::LoanableCollection::size_type>(strings.size()));
    for (std::size_t i = 0; i < strings.size(); ++i) {
      seq[static_cast<dds::LoanableCollection::size_type>(i)] = strings[i].c_str();
    }
  }
  std::vector<std::string> strings;
  dds::LoanableSequence<const char*> seq;
};

template <class PubSub, class Sample>
SerializedPayload_t serialized(Sample s) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&s)());
  EXPECT_TRUE(type.serialize(&s, &payload));
  return payload;
}

std::uint32_t code(const ReturnCode_t& r) { return r(); }
const std::uint32_t kOk = code(ReturnCode_t::RETCODE_OK);
const std::uint32_t kBad = code(ReturnCode_t::RETCODE_BAD_PARAMETER);

bool passes(const dds::IContentFilter* f, const SerializedPayload_t& payload) {
  return f->evaluate(payload, dds::IContentFilter::FilterSampleInfo{},
                     eprosima::fastrtps::rtps::GUID_t::unknown());
}

class ContentFilter : public ::testing::Test {
 protected:
  dds::IContentFilter* make(const char* type, const char* expression,
                            std::vector<std::string> values,
                            ReturnCode_t want = ReturnCode_t::RETCODE_OK) {
    Params p(std::move(values));
    dds::IContentFilter* f = nullptr;
    EXPECT_EQ(
        code(factory_.create_content_filter(kFilterClass, type, nullptr, expression, p.seq, f)),
        code(want));
    if (f != nullptr) made_.push_back(f);
    return f;
  }
  ReturnCode_t update(dds::IContentFilter*& f, std::vector<std::string> values) {
    Params p(std::move(values));
    return factory_.create_content_filter(kFilterClass, "uavinspect::msgs::PositionSample", nullptr,
                                          nullptr, p.seq, f);
  }
  void TearDown() override {
    for (auto* f : made_) EXPECT_EQ(code(factory_.delete_content_filter(kFilterClass, f)), kOk);
  }
  ContentFilterFactory factory_;
  std::vector<dds::IContentFilter*> made_;
};

TEST_F(ContentFilter, StateFilterPassesOnlyTheNamedUav) {
  auto* f = make("uavinspect::msgs::MeasuredState", "uav = %0", {"7"});
  ASSERT_NE(f, nullptr);
  for (int uav : {0, 6, 7, 8, 255}) {
    msgs::MeasuredState s;
    s.uav(uav);
    s.sender(7);  // the second long must not matter
    EXPECT_EQ(passes(f, serialized<msgs::MeasuredStatePubSubType>(s)), uav == 7) << uav;
  }
}

TEST_F(ContentFilter, RecipientFilterReadsTheSecondKeyOfBitsetsAndReplies) {
  auto* bits = make("uavinspect::msgs::BitsetSample", "recipient = %0", {"3"});
  auto* reply = make("uavinspect::msgs::PositionReply", "recipient = %0", {"3"});
  ASSERT_NE(bits, nullptr);
  ASSERT_NE(reply, nullptr);
  for (int sender : {2, 3}) {
    for (int recipient : {1, 3, 4}) {
      msgs::BitsetSample b;
      b.sender(sender);
      b.recipient(recipient);
      b.words(std::vector<std::uint64_t>{~0ULL, 5ULL});
      EXPECT_EQ(passes(bits, serialized<msgs::BitsetSamplePubSubType>(b)), recipient == 3);
      msgs::PositionReply r;
      r.sender(sender);
      r.recipient(recipient);
      EXPECT_EQ(passes(reply, serialized<msgs::PositionReplyPubSubType>(r)), recipient == 3);
    }
  }
}

msgs::PositionSample position(double x, double y, double z) {
  msgs::PositionSample s;
  s.sender(1);
  s.step(41);
  s.t(0.41);
  s.px(x);
  s.py(y);
  s.pz(z);
  return s;
}

TEST_F(ContentFilter, BoxFilterIsInclusiveAndRejectsNaN) {
  // The box [10, 20] x [-5, 5] x [0, 30.5], as box_parameters() writes it.
  auto* f = make("uavinspect::msgs::PositionSample", kPositionFilter,
                 {"10.000", "20.000", "-5.000", "5.000", "0.000", "30.500"});
  ASSERT_NE(f, nullptr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double x, y, z;
    bool in;
  };
  for (const Case& c :
       {Case{15, 0, 1, true}, Case{10, -5, 0, true}, Case{20, 5, 30.5, true},
        Case{9.999, 0, 1, false}, Case{20.001, 0, 1, false}, Case{15, 5.001, 1, false},
        Case{15, 0, -0.001, false}, Case{15, 0, 30.501, false}, Case{nan, 0, 1, false},
        Case{15, nan, 1, false}, Case{15, 0, nan, false}}) {
    EXPECT_EQ(passes(f, serialized<msgs::PositionSamplePubSubType>(position(c.x, c.y, c.z))), c.in)
        << c.x << " " << c.y << " " << c.z;
  }
}

TEST_F(ContentFilter, NewParametersMoveTheBoxAndBadOnesKeepTheOldOne) {
  auto* f =
      make("uavinspect::msgs::PositionSample", kPositionFilter, {"0", "1", "0", "1", "0", "1"});
  ASSERT_NE(f, nullptr);
  const auto far = serialized<msgs::PositionSamplePubSubType>(position(50, 50, 50));
  const auto near = serialized<msgs::PositionSamplePubSubType>(position(0.5, 0.5, 0.5));
  EXPECT_FALSE(passes(f, far));
  dds::IContentFilter* g = f;
  ASSERT_EQ(code(update(g, {"40", "60", "40", "60", "40", "60"})), kOk);
  EXPECT_EQ(g, f);  // updated in place
  EXPECT_TRUE(passes(f, far));
  EXPECT_FALSE(passes(f, near));
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"0", "1", "0", "1", "0"},
                                              {"0", "1", "0", "1", "0", "x"},
                                              {"0", "1", "0", "1", "0", "1.5m"}}) {
    EXPECT_EQ(code(update(g, bad)), kBad);
    EXPECT_TRUE(passes(f, far));
    EXPECT_FALSE(passes(f, near));
  }
}

// The flower rule's region: balls "x y z r" after the box; a position passes when it lies in the
// box and in one ball, and region_parameters() rounds the region outwards.
TEST_F(ContentFilter, BallParametersCutTheBoxToTheirUnion) {
  PositionRegion region(Box{{0, 0, 0}, {100, 100, 100}});
  region.balls = {{Vec3(10, 10, 10), 5.0}, {Vec3(30.0004, 10, 10), 2.0}};
  const std::vector<std::string> params = region_parameters(region);
  ASSERT_EQ(params.size(), 8u);
  EXPECT_EQ(params[6], "10.000 10.000 10.000 5.002");
  EXPECT_EQ(params[7], "30.000 10.000 10.000 2.002");
  auto* f = make("uavinspect::msgs::PositionSample", kPositionFilter, params);
  ASSERT_NE(f, nullptr);
  struct Case {
    double x, y, z;
    bool in;
  };
  for (const Case& c : {Case{10, 10, 10, true}, Case{15, 10, 10, true}, Case{10, 14.9, 10, true},
                        Case{20, 10, 10, false}, Case{32.0004, 10, 10, true},
                        Case{30, 12.5, 10, false}, Case{50, 50, 50, false}}) {
    EXPECT_EQ(passes(f, serialized<msgs::PositionSamplePubSubType>(position(c.x, c.y, c.z))), c.in)
        << c.x << " " << c.y << " " << c.z;
    // Whatever the region holds passes the rounded filter.
    if (region.contains(Vec3(c.x, c.y, c.z))) EXPECT_TRUE(c.in);
  }
  // Back to the box alone, then bad balls: refused, the box kept.
  dds::IContentFilter* g = f;
  ASSERT_EQ(code(update(g, {"0", "100", "0", "100", "0", "100"})), kOk);
  const auto outside_balls = serialized<msgs::PositionSamplePubSubType>(position(50, 50, 50));
  EXPECT_TRUE(passes(f, outside_balls));
  const std::vector<std::string> box{"0", "100", "0", "100", "0", "100"};
  for (const std::string& ball :
       {"1 2 3", "1 2 3 -1", "1 2 3 4 5", "1  2 3 4", "a b c d", "1 2 3 4 "}) {
    std::vector<std::string> bad = box;
    bad.push_back(ball);
    EXPECT_EQ(code(update(g, bad)), kBad) << ball;
    EXPECT_TRUE(passes(f, outside_balls)) << ball;
  }
  std::vector<std::string> too_many = box;
  too_many.resize(6 + kMaxRegionBalls + 1, "1 1 1 1");
  EXPECT_EQ(code(update(g, too_many)), kBad);
  too_many.pop_back();
  EXPECT_EQ(code(update(g, too_many)), kOk);
  EXPECT_FALSE(passes(f, outside_balls));
}

TEST_F(ContentFilter, UnknownExpressionsTypesAndParametersAreRefused) {
  const auto bad = ReturnCode_t::RETCODE_BAD_PARAMETER;
  EXPECT_EQ(make("uavinspect::msgs::MeasuredState", "uav > %0", {"1"}, bad), nullptr);
  EXPECT_EQ(make("uavinspect::msgs::Command", "uav = %0", {"1"}, bad), nullptr);
  EXPECT_EQ(
      make("uavinspect::msgs::MeasuredState", kPositionFilter, {"0", "1", "0", "1", "0", "1"}, bad),
      nullptr);
  EXPECT_EQ(make("uavinspect::msgs::MeasuredState", "uav = %0", {"one"}, bad), nullptr);
  EXPECT_EQ(make("uavinspect::msgs::MeasuredState", "uav = %0", {"1", "2"}, bad), nullptr);
  Params p({"1"});
  dds::IContentFilter* f = nullptr;
  EXPECT_EQ(code(factory_.create_content_filter("DDSSQL", "uavinspect::msgs::MeasuredState",
                                                nullptr, "uav = %0", p.seq, f)),
            kBad);
  EXPECT_EQ(f, nullptr);
}

TEST_F(ContentFilter, TruncatedSamplePassesNoFilter) {
  auto* f = make("uavinspect::msgs::PositionSample", kPositionFilter,
                 {"0", "100", "0", "100", "0", "100"});
  ASSERT_NE(f, nullptr);
  auto payload = serialized<msgs::PositionSamplePubSubType>(position(1, 2, 3));
  EXPECT_TRUE(passes(f, payload));
  payload.length = 20;  // header, sender, step, t: no position
  EXPECT_FALSE(passes(f, payload));
}

}  // namespace
}  // namespace uavinspect::runtime
