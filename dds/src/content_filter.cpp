#include "uavinspect/dds/content_filter.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <charconv>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::runtime {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// What a filter reads from the front of a sample (CDR, after the encapsulation header).
enum class Kind {
  kFirstKey,   // the first long: MeasuredState.uav
  kSecondKey,  // the second long: BitsetSample.recipient, PositionReply.recipient
  kBox,        // PositionSample: long sender, long long step, double t, px, py, pz
};

class Filter final : public dds::IContentFilter {
 public:
  explicit Filter(Kind kind) : kind_(kind) {}

  // Parameters as DDSSQL takes them: an integer for the keys, six numbers for the box; then,
  // for the box only, up to kMaxRegionBalls balls "x y z r" (participant.hpp).
  [[nodiscard]] bool set(const dds::IContentFilterFactory::ParameterSeq& params) {
    using Size = eprosima::fastdds::dds::LoanableCollection::size_type;
    if (kind_ != Kind::kBox) {
      if (params.length() != 1) return false;
      const std::string_view s = params[0];
      std::int32_t v = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
      key_ = v;
      return true;
    }
    if (params.length() < 6 || params.length() > 6 + kMaxRegionBalls) return false;
    double box[6];
    for (Size i = 0; i < 6; ++i) {
      if (!numbers(params[i], &box[i], 1)) return false;
    }
    std::vector<double> balls;
    for (Size i = 6; i < params.length(); ++i) {
      double b[4];
      if (!numbers(params[i], b, 4) || !(b[3] >= 0.0)) return false;
      balls.insert(balls.end(), b, b + 4);
    }
    std::memcpy(box_, box, sizeof box);
    balls_ = std::move(balls);
    return true;
  }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*info*/,
                const GUID_t& /*reader*/) const override {
    try {
      eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
      eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                 eprosima::fastcdr::Cdr::DDS_CDR);
      cdr.read_encapsulation();
      std::int32_t first = 0, second = 0;
      cdr >> first;
      if (kind_ == Kind::kFirstKey) return first == key_;
      if (kind_ == Kind::kSecondKey) {
        cdr >> second;
        return second == key_;
      }
      std::int64_t step = 0;
      double t = 0.0, p[3];
      cdr >> step >> t >> p[0] >> p[1] >> p[2];
      // As DDSSQL's "px >= %0 AND px <= %1 ...": a NaN coordinate passes no comparison.
      for (int i = 0; i < 3; ++i) {
        if (!(p[i] >= box_[2 * i] && p[i] <= box_[2 * i + 1])) return false;
      }
      if (balls_.empty()) return true;
      for (std::size_t b = 0; b < balls_.size(); b += 4) {
        const double dx = p[0] - balls_[b], dy = p[1] - balls_[b + 1], dz = p[2] - balls_[b + 2];
        if (dx * dx + dy * dy + dz * dz <= balls_[b + 3] * balls_[b + 3]) return true;
      }
      return false;
    } catch (const std::exception&) {
      return false;  // a truncated sample passes no filter
    }
  }

 private:
  // `count` numbers separated by single spaces, nothing else.
  static bool numbers(std::string_view s, double* out, int count) {
    const char* at = s.data();
    const char* end = s.data() + s.size();
    for (int i = 0; i < count; ++i) {
      if (i > 0) {
        if (at == end || *at != ' ') return false;
        ++at;
      }
      const auto r = std::from_chars(at, end, out[i]);
      if (r.ec != std::errc()) return false;
      at = r.ptr;
    }
    return at == end;
  }

  Kind kind_;
  std::int32_t key_ = 0;
  double box_[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<double> balls_;  ///< x, y, z, r per ball; empty: the box alone
};

// The filter for `expression` on `type`, or nothing when this factory does not know the pair.
std::optional<Kind> kind_of(std::string_view type, std::string_view expression) {
  if (expression == "uav = %0" && type == "uavinspect::msgs::MeasuredState") return Kind::kFirstKey;
  if (expression == "recipient = %0" &&
      (type == "uavinspect::msgs::BitsetSample" || type == "uavinspect::msgs::PositionReply")) {
    return Kind::kSecondKey;
  }
  if (expression == kPositionFilter && type == "uavinspect::msgs::PositionSample")
    return Kind::kBox;
  return std::nullopt;
}

}  // namespace

ReturnCode_t ContentFilterFactory::create_content_filter(const char* filter_class_name,
                                                         const char* type_name,
                                                         const dds::TopicDataType* /*data_type*/,
                                                         const char* filter_expression,
                                                         const ParameterSeq& filter_parameters,
                                                         dds::IContentFilter*& filter) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kFilterClass) != 0 ||
      type_name == nullptr) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_expression == nullptr) {  // new parameters for an existing filter
    auto* existing = dynamic_cast<Filter*>(filter);
    if (existing == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    Filter trial = *existing;  // the filter keeps its old parameters when the new ones are bad
    if (!trial.set(filter_parameters)) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    *existing = trial;
    return ReturnCode_t::RETCODE_OK;
  }
  const std::optional<Kind> kind = kind_of(type_name, filter_expression);
  if (!kind) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  auto created = std::make_unique<Filter>(*kind);
  if (!created->set(filter_parameters)) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter != nullptr) delete_content_filter(filter_class_name, filter);
  filter = created.release();
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t ContentFilterFactory::delete_content_filter(const char* /*filter_class_name*/,
                                                         dds::IContentFilter* filter) {
  auto* f = dynamic_cast<Filter*>(filter);
  if (f == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  delete f;
  return ReturnCode_t::RETCODE_OK;
}

void register_content_filters(dds::DomainParticipant* participant) {
  static ContentFilterFactory factory;  // outlives every participant of the process
  if (participant->register_content_filter_factory(kFilterClass, &factory) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("could not register the content filter class ") +
                             kFilterClass);
  }
}

}  // namespace uavinspect::runtime
