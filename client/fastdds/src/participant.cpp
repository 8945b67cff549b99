#include "participant.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <cstdlib>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

namespace graspd::fastdds {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

/// The IPv4 addresses of this host's interfaces.
std::vector<std::string> host_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN];
    const auto* a = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (inet_ntop(AF_INET, &a->sin_addr, text, sizeof text)) out.emplace_back(text);
  }
  freeifaddrs(list);
  return out;
}

/// The default participant profile of a Fast DDS XML file, read the way rmw_fastrtps reads it:
/// through FASTRTPS_DEFAULT_PROFILES_FILE, before the factory loads its profiles.
dds::DomainParticipantQos profile_qos(const std::string& file) {
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", file.c_str(), 1);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_profiles() != ReturnCode::RETCODE_OK) {
    throw DdsError("cannot load the Fast DDS profiles in '" + file + "'");
  }
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (qos.transport().use_builtin_transports) {
    throw DdsError("'" + file + "' has no default participant profile with its own transport (is_default_profile=\"true\", "
                   "useBuiltinTransports false)");
  }
  qos.name("graspd-fastdds-client");
  return qos;
}

dds::DomainParticipantQos participant_qos(const TransportOptions& transport) {
  if (!transport.profile_file.empty()) return profile_qos(transport.profile_file);
  if (!IPLocator::isIPv4(transport.interface_address)) {
    throw DdsError("--interface '" + transport.interface_address + "' is not an IPv4 address");
  }
  // Fast DDS would only log that the whitelist filtered out every interface, and then find nobody.
  const auto local = host_addresses();
  if (std::find(local.begin(), local.end(), transport.interface_address) == local.end()) {
    std::string list;
    for (const auto& a : local) list += (list.empty() ? "" : ", ") + a;
    throw DdsError("--interface " + transport.interface_address + " is not an address of this host (it has " + list +
                   ")");
  }
  dds::DomainParticipantQos qos;
  qos.name("graspd-fastdds-client");

  // Only UDPv4 on the one interface: no shared memory (Cyclone has none in Debian) and no
  // interface graspd's config does not listen on.
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {transport.interface_address};
  // An initial peer without a port stands for the discovery ports of participant ids
  // 0 .. maxInitialPeersRange - 1 (default 4): reach every index Cyclone may give graspd's processes.
  udp->maxInitialPeersRange = kMaxCycloneParticipantIndex + 1;
  qos.transport().user_transports.push_back(udp);

  // graspd's config allows no multicast: announce by unicast to the peers.
  const std::vector<std::string> peers =
      transport.peers.empty() ? std::vector<std::string>{transport.interface_address} : transport.peers;
  for (const auto& address : peers) {
    if (!IPLocator::isIPv4(address)) throw DdsError("--peer '" + address + "' is not an IPv4 address");
    Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(peer, address);
    peer.port = 0;  // every participant id's discovery port, see maxInitialPeersRange
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  return qos;
}

}  // namespace

void route_fastdds_log_to_stderr() {
  auto consumer = std::make_unique<dds::StdoutErrConsumer>();
  consumer->stderr_threshold(dds::Log::Kind::Info);
  dds::Log::ClearConsumers();
  dds::Log::RegisterConsumer(std::move(consumer));
  // Errors only: Fast DDS 2.9 warns about every discovery dispose a Cyclone peer sends (it expects a
  // 16-byte key hash where Cyclone sends the serialized key) and then relies on the lease instead.
  dds::Log::SetVerbosity(dds::Log::Kind::Error);
}

Participant::Participant(uint32_t domain, const TransportOptions& transport, const std::string& partition) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(domain, participant_qos(transport));
  if (!participant_) {
    throw DdsError("cannot join DDS domain " + std::to_string(domain) + " on " + transport.interface_address +
                   " (is the address one of this host's interfaces? is the domain id at most 232?)");
  }
  dds::PublisherQos publisher_qos = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos subscriber_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  if (!partition.empty()) {
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create a DDS publisher and subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::topic(const std::string& name, dds::TypeSupport type) {
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() && type.register_type(participant_) != ReturnCode::RETCODE_OK) {
    throw DdsError("cannot register type " + type_name);
  }
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name + " (" + type_name + ")");
  return t;
}

dds::DataWriter* Participant::writer(dds::Topic* topic, const dds::DataWriterQos& qos) {
  dds::DataWriter* w = publisher_->create_datawriter(topic, qos);
  if (!w) throw DdsError("cannot create a writer on " + topic->get_name());
  return w;
}

dds::DataReader* Participant::reader(dds::Topic* topic, const dds::DataReaderQos& qos) {
  dds::DataReader* r = subscriber_->create_datareader(topic, qos);
  if (!r) throw DdsError("cannot create a reader on " + topic->get_name());
  return r;
}

dds::DataWriterQos writer_qos(dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability,
                              dds::HistoryQosPolicyKind history, int32_t depth) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  qos.history().kind = history;
  qos.history().depth = depth;
  // Fast DDS heartbeats every 3 s by default: a fragment the reader missed would wait that long.
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  return qos;
}

dds::DataReaderQos reader_qos(dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability,
                              dds::HistoryQosPolicyKind history, int32_t depth) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  qos.history().kind = history;
  qos.history().depth = depth;
  qos.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  return qos;
}

void enable_heartbeat_on_demand(dds::DataWriterQos& qos) {
  qos.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(24 * 3600, 0);
}

void send_heartbeat(dds::DataWriter* writer) { writer->assert_liveliness(); }

int matched_readers(dds::DataWriter* writer) {
  dds::PublicationMatchedStatus s;
  writer->get_publication_matched_status(s);
  return s.current_count;
}

int matched_writers(dds::DataReader* reader) {
  dds::SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count;
}

}  // namespace graspd::fastdds
