#pragma once
/// @file
/// Which peers a participant's endpoints could not match, and why. DDS matches a reader and a
/// writer of one topic only when their types are assignable and their QoS compatible; otherwise
/// both sides just never see each other, and only a status counter says so. MismatchWatch turns
/// those counters into sentences a user can act on: the topic, the peer (its program, pid and host
/// as Cyclone announces them) and what differs.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "graspd/common/dds.hpp"

namespace graspd::dds {

/// One remote endpoint that one of ours could not match.
struct PeerMismatch {
  std::string topic;   ///< e.g. "graspd/v1/grasp_result"
  std::string peer;    ///< "python3 (pid 4242 on host robot-1)", or the participant's GUID
  std::string reason;  ///< what differs: the type, or the QoS policy
  bool peer_is_writer = false;
};

/// Watches every reader and writer of one participant (created before or after the watch).
class MismatchWatch {
 public:
  explicit MismatchWatch(const Participant& participant);
  ~MismatchWatch();
  MismatchWatch(const MismatchWatch&) = delete;
  MismatchWatch& operator=(const MismatchWatch&) = delete;

  /// The peers found unmatched since the last call whose endpoints an endpoint of ours reported
  /// incompatible (type or QoS); each peer participant and topic is reported once in the watch's life.
  std::vector<PeerMismatch> poll();

 private:
  void scan(dds_entity_t ours, bool ours_is_writer, dds_qos_policy_id_t last_policy, std::vector<PeerMismatch>& out);
  std::string describe_participant(const dds_guid_t& key);

  const Participant& participant_;
  dds_guid_t own_{};
  Entity publications_, subscriptions_, participants_;  // built-in topic readers
  std::map<dds_entity_t, uint32_t> incompatible_seen_;  // per endpoint: DDS's count at the last poll
  std::set<std::string> reported_;  // participant GUID + topic
};

}  // namespace graspd::dds
