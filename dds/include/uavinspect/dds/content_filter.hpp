#pragma once
// The project's own content filters (Fast DDS filter class kFilterClass): the four expressions
// the runtime uses, evaluated on the serialized sample by reading its leading fields.
//
// Why not Fast DDS's DDSSQL filter: it evaluates each sample by building a DynamicData of the
// whole type (and throws and catches std::invalid_argument inside while doing so); at 20 agent
// processes that was 46 % of an agent's CPU time (perf, docs/performance.md, "Content filters").
// Filtering stays at the writer (every process registers the factory, so the writer side can
// build the reader's filter from its discovery data) and at the reader; the expressions, their
// parameters and what passes are the same as with DDSSQL.
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace uavinspect::runtime {

/// Fast DDS filter class name of the factory below.
inline constexpr const char* kFilterClass = "UAVINSPECT";

/// "uav = %0" (MeasuredState), "recipient = %0" (BitsetSample, PositionReply) and
/// kPositionFilter (PositionSample, participant.hpp). Anything else: RETCODE_BAD_PARAMETER.
class ContentFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter) override;
};

/// Registers one process-wide ContentFilterFactory with `participant` as kFilterClass.
void register_content_filters(eprosima::fastdds::dds::DomainParticipant* participant);

}  // namespace uavinspect::runtime
