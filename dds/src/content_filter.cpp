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

#include "uavinspect/dds/participant.hpp"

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

  // Parameters as DDSSQL takes them: an integer for the keys, six numbers for the box.
  [[nodiscard]] bool set(const dds::IContentFilterFactory::ParameterSeq& params) {
    using Size = eprosima::fastdds::dds::LoanableCollection::size_type;
    const Size want = kind_ == Kind::kBox ? 6 : 1;
    if (params.length() != want) return false;
    if (kind_ != Kind::kBox) {
      const std::string_view s = params[0];
      std::int32_t v = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
      key_ = v;
      return true;
    }
    double box[6];
    for (Size i = 0; i < 6; ++i) {
      const std::string_view s = params[i];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), box[i]);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
    }
    std::memcpy(box_, box, sizeof box);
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
      return true;
    } catch (const std::exception&) {
      return false;  // a truncated sample passes no filter
    }
  }

 private:
  Kind kind_;
  std::int32_t key_ = 0;
  double box_[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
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
