#include "observer.hpp"

#include "uavinspect/dds/convert.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/security.hpp"

namespace uavinspect::launcher {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct Observer::Entities {
  std::unique_ptr<runtime::Participant> p;
  dds::DataReader* status_r = nullptr;
  dds::DataReader* truth_r = nullptr;
};

Observer::Observer(const RunOptions& o, int domain, int agents) : e_(std::make_unique<Entities>()) {
  runtime::TransportOptions t;
  t.domain = domain;
  t.qos_file = o.qos;
  t.profile = o.profile;
  t.expected_participants = agents + 2;
  t.team_size = agents;
  t.identity = runtime::kLauncherIdentity;
  t.secure_dir = o.secure;
  t.discovery_server = o.discovery_server;
  e_->p = std::make_unique<runtime::Participant>(t, "uavinspect-launcher");
  runtime::Participant& p = *e_->p;
  e_->status_r = p.reader(p.topic(runtime::topic::kStatus), "uavinspect_mission_status_reader");
  if (o.view) e_->truth_r = p.reader(p.topic(runtime::topic::kTruth), "uavinspect_truth_reader");
}

Observer::~Observer() = default;

namespace {
/// Takes every valid sample of `r` (wire type W), converted.
template <class W, class M>
void take_all(dds::DataReader* r, std::vector<M>& out) {
  if (r == nullptr) return;
  W s;
  dds::SampleInfo info;
  while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) out.push_back(runtime::from_wire(s));
  }
}
}  // namespace

void Observer::take(std::vector<runtime::StatusMsg>& status,
                    std::vector<runtime::TruthMsg>& truth) {
  take_all<msgs::MissionStatus>(e_->status_r, status);
  take_all<msgs::GroundTruth>(e_->truth_r, truth);
}

}  // namespace uavinspect::launcher
