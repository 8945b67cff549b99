#include "graspd/common/peer_mismatch.hpp"

#include <cstring>

#include <fmt/format.h>

namespace graspd::dds {
namespace {

constexpr size_t kMaxChildren = 256;    // entities under one participant or publisher (graspd has ~40)
constexpr uint32_t kMaxSamples = 4096;  // discovered endpoints read per scan
constexpr size_t kMaxMatched = 256;     // peers matched by one endpoint

std::vector<dds_entity_t> children(dds_entity_t parent) {
  std::vector<dds_entity_t> out(kMaxChildren);
  const dds_return_t n = dds_get_children(parent, out.data(), out.size());
  out.resize(n < 0 ? 0 : std::min(static_cast<size_t>(n), out.size()));
  return out;
}

bool same(const dds_guid_t& a, const dds_guid_t& b) { return std::memcmp(a.v, b.v, sizeof a.v) == 0; }

std::string hex(const dds_guid_t& g) {
  std::string s;
  for (unsigned char c : g.v) s += fmt::format("{:02x}", c);
  return s;
}

std::string entity_name(dds_entity_t topic, bool type) {
  char buf[512] = {0};
  const dds_return_t rc = type ? dds_get_type_name(topic, buf, sizeof buf) : dds_get_name(topic, buf, sizeof buf);
  return rc < 0 ? std::string() : std::string(buf);
}

/// A QoS's partitions; none means the default partition "".
std::set<std::string> partitions(const dds_qos_t* qos) {
  std::set<std::string> out;
  uint32_t n = 0;
  char** ps = nullptr;
  if (qos && dds_qget_partition(qos, &n, &ps)) {
    for (uint32_t i = 0; i < n; ++i) {
      out.insert(ps[i] ? ps[i] : "");
      dds_free(ps[i]);
    }
    dds_free(ps);
  }
  if (out.empty()) out.insert("");
  return out;
}

/// The partitions of an endpoint of ours (its publisher's or subscriber's).
std::set<std::string> own_partitions(dds_entity_t endpoint) {
  dds_qos_t* qos = dds_create_qos();
  std::set<std::string> out;
  if (dds_get_qos(dds_get_parent(endpoint), qos) >= 0) out = partitions(qos);
  dds_delete_qos(qos);
  return out.empty() ? std::set<std::string>{""} : out;
}

bool overlap(const std::set<std::string>& a, const std::set<std::string>& b) {
  for (const auto& x : a)
    if (b.count(x)) return true;
  return false;
}

const char* policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation (graspd's types are @final: XCDR1)";
    default:
      return "a QoS policy";
  }
}

/// Why `reader` (requested) and `writer` (offered) do not match, from what discovery tells.
std::string reason(const std::string& our_type, const std::string& their_type, const dds_qos_t* writer,
                   const dds_qos_t* reader, dds_qos_policy_id_t last_policy) {
  if (!their_type.empty() && their_type != our_type) {
    return fmt::format("its type is {}, graspd's is {}", their_type, our_type);
  }
  dds_reliability_kind_t w_rel = DDS_RELIABILITY_BEST_EFFORT, r_rel = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(writer, &w_rel, &blocking) && dds_qget_reliability(reader, &r_rel, &blocking) &&
      r_rel == DDS_RELIABILITY_RELIABLE && w_rel != DDS_RELIABILITY_RELIABLE) {
    return "QoS: the reader asks for reliable delivery, the writer is best effort";
  }
  dds_durability_kind_t w_dur = DDS_DURABILITY_VOLATILE, r_dur = DDS_DURABILITY_VOLATILE;
  if (dds_qget_durability(writer, &w_dur) && dds_qget_durability(reader, &r_dur) && r_dur > w_dur) {
    return "QoS: the reader asks for a durability the writer does not offer (transient-local vs volatile)";
  }
  // Reliability and durability are compared above; when the newest incompatibility was one of
  // those, another peer caused it, and this one's is its type.
  if (last_policy == DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID || last_policy == DDS_INVALID_QOS_POLICY_ID ||
      last_policy == DDS_RELIABILITY_QOS_POLICY_ID || last_policy == DDS_DURABILITY_QOS_POLICY_ID) {
    return fmt::format(
        "its type {} differs from graspd's in its members or enum literals (a type built from "
        "another version of the IDL?)",
        our_type);
  }
  return fmt::format("QoS: {}", policy_name(last_policy));
}

/// Reads every sample of a built-in topic reader (on loan) and calls fn on each valid one.
template <class T, class Fn>
void each_sample(dds_entity_t reader, Fn&& fn) {
  std::vector<void*> samples(kMaxSamples, nullptr);
  std::vector<dds_sample_info_t> infos(kMaxSamples);
  const dds_return_t n = dds_read(reader, samples.data(), infos.data(), kMaxSamples, kMaxSamples);
  if (n <= 0) return;
  for (dds_return_t i = 0; i < n; ++i) {
    if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE) fn(*static_cast<const T*>(samples[i]));
  }
  dds_return_loan(reader, samples.data(), n);
}

}  // namespace

MismatchWatch::MismatchWatch(const Participant& participant)
    : participant_(participant),
      publications_(check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                          "dds_create_reader(DCPSPublication)")),
      subscriptions_(
          check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                "dds_create_reader(DCPSSubscription)")),
      participants_(check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                          "dds_create_reader(DCPSParticipant)")) {
  check(dds_get_guid(participant.handle(), &own_), "dds_get_guid");
}

MismatchWatch::~MismatchWatch() = default;

std::vector<PeerMismatch> MismatchWatch::poll() {
  std::vector<PeerMismatch> out;
  // Every writer and reader under the participant's publishers and subscribers.
  for (dds_entity_t group : children(participant_.handle())) {
    for (dds_entity_t e : children(group)) {
      dds_offered_incompatible_qos_status_t offered{};
      dds_requested_incompatible_qos_status_t requested{};
      bool is_writer = false;
      uint32_t total = 0;
      dds_qos_policy_id_t policy = DDS_INVALID_QOS_POLICY_ID;
      if (dds_get_offered_incompatible_qos_status(e, &offered) == DDS_RETCODE_OK) {
        is_writer = true;
        total = offered.total_count;
        policy = static_cast<dds_qos_policy_id_t>(offered.last_policy_id);
      } else if (dds_get_requested_incompatible_qos_status(e, &requested) == DDS_RETCODE_OK) {
        total = requested.total_count;
        policy = static_cast<dds_qos_policy_id_t>(requested.last_policy_id);
      } else {
        continue;  // a topic, a condition, a built-in reader's subscriber
      }
      uint32_t& seen = incompatible_seen_[e];
      if (total > seen) scan(e, is_writer, policy, out);
      seen = total;
    }
  }
  return out;
}

void MismatchWatch::scan(dds_entity_t ours, bool ours_is_writer, dds_qos_policy_id_t last_policy,
                         std::vector<PeerMismatch>& out) {
  const dds_entity_t topic_entity = dds_get_topic(ours);
  const std::string topic = entity_name(topic_entity, false), type = entity_name(topic_entity, true);
  const std::set<std::string> our_partitions = own_partitions(ours);
  std::vector<dds_guid_t> matched;
  std::vector<dds_instance_handle_t> handles(kMaxMatched);
  const dds_return_t n = ours_is_writer ? dds_get_matched_subscriptions(ours, handles.data(), handles.size())
                                        : dds_get_matched_publications(ours, handles.data(), handles.size());
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, static_cast<dds_return_t>(handles.size())); ++i) {
    dds_builtintopic_endpoint_t* m = ours_is_writer ? dds_get_matched_subscription_data(ours, handles[i])
                                                    : dds_get_matched_publication_data(ours, handles[i]);
    if (!m) continue;
    matched.push_back(m->key);
    dds_builtintopic_free_endpoint(m);
  }
  dds_qos_t* our_qos = dds_create_qos();
  dds_get_qos(ours, our_qos);
  // A writer of ours is matched against remote readers (subscriptions), a reader against writers.
  const dds_entity_t remote = ours_is_writer ? subscriptions_.handle() : publications_.handle();
  std::vector<std::pair<std::string, dds_guid_t>> found;  // reason, peer participant
  each_sample<dds_builtintopic_endpoint_t>(remote, [&](const dds_builtintopic_endpoint_t& e) {
    if (!e.topic_name || topic != e.topic_name || same(e.participant_key, own_)) return;
    for (const auto& m : matched)
      if (same(m, e.key)) return;
    if (!overlap(partitions(e.qos), our_partitions)) return;  // another service's: not ours to match
    const std::string their_type = e.type_name ? e.type_name : "";
    found.emplace_back(ours_is_writer ? reason(type, their_type, our_qos, e.qos, last_policy)
                                      : reason(type, their_type, e.qos, our_qos, last_policy),
                       e.participant_key);
  });
  dds_delete_qos(our_qos);
  for (const auto& [why, key] : found) {
    if (!reported_.insert(hex(key) + " " + topic).second) continue;
    out.push_back({topic, describe_participant(key), why, !ours_is_writer});
  }
}

std::string MismatchWatch::describe_participant(const dds_guid_t& key) {
  std::string described = "participant " + hex(key);
  each_sample<dds_builtintopic_participant_t>(participants_.handle(), [&](const dds_builtintopic_participant_t& p) {
    if (!same(p.key, key) || !p.qos) return;
    // Cyclone announces these properties for every participant it creates.
    const auto prop = [&](const char* name) {
      char* value = nullptr;
      std::string s;
      if (dds_qget_prop(p.qos, name, &value) && value) s = value;
      dds_free(value);
      return s;
    };
    const std::string exe = prop("__ProcessName"), pid = prop("__Pid"), host = prop("__Hostname");
    if (!exe.empty() || !pid.empty()) {
      described = fmt::format("{} (pid {} on host {}, participant {})", exe.empty() ? "a program" : exe,
                              pid.empty() ? "?" : pid, host.empty() ? "?" : host, hex(key));
    }
  });
  return described;
}

}  // namespace graspd::dds
