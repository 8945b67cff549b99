#pragma once
/// @file
/// A Fast DDS participant configured in code to find graspd's Cyclone DDS participants
/// (deploy/cyclonedds.xml: one interface, no multicast, unicast peers, participant index auto up
/// to 60), and the QoS of the endpoints the client creates.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace graspd::fastdds {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// Where the participant talks: the one interface it uses and the hosts it announces itself to.
struct TransportOptions {
  std::string interface_address = "127.0.0.1";  ///< IPv4 address of the network interface to use
  std::vector<std::string> peers;               ///< IPv4 hosts to discover; empty = interface_address
  std::string profile_file;  ///< Fast DDS XML whose default participant profile replaces the two above
};

/// Highest Cyclone participant index graspd's config lets a participant take (MaxAutoParticipantIndex).
constexpr uint32_t kMaxCycloneParticipantIndex = 60;

/// A DDS entity the client could not create (bad interface, domain id, ...).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sends Fast DDS's own log to stderr (its default goes to stdout, where the results go).
void route_fastdds_log_to_stderr();

/// One DomainParticipant with a publisher and a subscriber; deletes everything it created.
class Participant {
 public:
  /// Joins `domain`; throws DdsError when Fast DDS refuses the configuration. `partition`: the
  /// only partition of the publisher and the subscriber (graspd's service name, as graspd --service
  /// makes it); empty = the default partition.
  Participant(uint32_t domain, const TransportOptions& transport, const std::string& partition = "");
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic `name` of the generated type PubSubType (registered on first use).
  template <class PubSubType>
  dds::Topic* topic(const std::string& name) {
    dds::TypeSupport type(new PubSubType());  // TypeSupport owns it; its only constructor takes a raw pointer
    return topic(name, type);
  }
  dds::DataWriter* writer(dds::Topic* topic, const dds::DataWriterQos& qos);
  dds::DataReader* reader(dds::Topic* topic, const dds::DataReaderQos& qos);

 private:
  dds::Topic* topic(const std::string& name, dds::TypeSupport type);

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

/// Writer QoS; reliable writers announce heartbeats often so that a lost fragment is repaired fast.
dds::DataWriterQos writer_qos(dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability,
                              dds::HistoryQosPolicyKind history, int32_t depth = 1);
/// Reader QoS; reliable readers answer heartbeats at once (Fast DDS waits 5 ms by default).
dds::DataReaderQos reader_qos(dds::ReliabilityQosPolicyKind reliability, dds::DurabilityQosPolicyKind durability,
                              dds::HistoryQosPolicyKind history, int32_t depth = 1);

/// Lets a reliable writer send a HEARTBEAT on demand (send_heartbeat), for Cyclone readers.
///
/// A Cyclone reliable volatile reader drops everything a writer wrote before the first HEARTBEAT
/// it accepted from that writer (ddsi q_receive.c handle_Heartbeat: the first heartbeat's range is
/// a gap). Fast DDS heartbeats once when it matches the reader and then only while samples are
/// unacknowledged; that one heartbeat can reach Cyclone before Cyclone has taken in our writer's
/// discovery data, and then the first sample is lost and acknowledged as if delivered. A
/// MANUAL_BY_TOPIC writer heartbeats on every assert_liveliness; the lease is long enough never to
/// lapse in one run.
void enable_heartbeat_on_demand(dds::DataWriterQos& qos);
/// Sends a HEARTBEAT to every matched reader (the writer needs enable_heartbeat_on_demand).
void send_heartbeat(dds::DataWriter* writer);

/// Number of readers the writer is matched with.
int matched_readers(dds::DataWriter* writer);
/// Number of writers the reader is matched with.
int matched_writers(dds::DataReader* reader);

}  // namespace graspd::fastdds
