#include "motioncue/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace motioncue::bus {

using eprosima::fastdds::dds::DomainParticipantFactory;

Transport parse_transport(const std::string& s) {
  if (s == "udp") return Transport::kUdpLoopback;
  if (s == "shm") return Transport::kShmLoopback;
  if (s == "lan") return Transport::kLan;
  throw std::runtime_error("transport '" + s + "' is not udp, shm or lan");
}

Participant::Participant(const ParticipantOptions& o) : reliable_(o.reliable_streams) {
  if (o.domain < 0 || o.domain > 101)
    throw std::runtime_error("domain " + std::to_string(o.domain) + " is not in 0..101");
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(o.qos_file) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(o.qos_file + ": cannot load the QoS profiles");
  const char* profile = o.transport == Transport::kUdpLoopback   ? "loopback_udp"
                        : o.transport == Transport::kShmLoopback ? "loopback_shm"
                                                                 : "lan";
  p_ = factory->create_participant_with_profile(o.domain, profile);
  if (p_ == nullptr)
    throw std::runtime_error(std::string("cannot create a participant with profile ") + profile);
  publisher_ = p_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = p_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("cannot create publisher or subscriber");
}

Participant::~Participant() {
  if (p_ == nullptr) return;
  p_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p_);
}

}  // namespace motioncue::bus
