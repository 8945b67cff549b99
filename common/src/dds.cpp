#include "graspd/common/dds.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>

#include "graspd/common/runtime.hpp"

namespace graspd::dds {

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) {
    throw Error(std::string(what) + " failed: " + dds_strretcode(rc));
  }
  return rc;
}

void Entity::reset() {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

namespace {
// Explicit domains are per process; participants of one process on one domain share it.
struct DomainRegistry {
  std::mutex mutex;
  std::map<uint32_t, std::pair<dds_entity_t, int>> domains;  // id -> (domain entity, users)
};
DomainRegistry& registry() {
  static DomainRegistry r;
  return r;
}
}  // namespace

namespace {
// A publisher (or subscriber) whose only partition is `name`.
dds_entity_t create_in_partition(dds_entity_t participant, const std::string& name, bool publisher) {
  dds_qos_t* qos = dds_create_qos();
  const char* partitions[] = {name.c_str()};
  dds_qset_partition(qos, 1, partitions);
  const dds_entity_t e = publisher ? dds_create_publisher(participant, qos, nullptr)
                                   : dds_create_subscriber(participant, qos, nullptr);
  dds_delete_qos(qos);
  return check(e, publisher ? "dds_create_publisher" : "dds_create_subscriber");
}
}  // namespace

Participant::Participant(uint32_t domain_id, const std::string& config_xml, const std::string& service)
    : domain_id_(domain_id), service_(service) {
  if (!service.empty()) {
    if (const std::string why = graspd::service_name_error(service); !why.empty()) throw Error(why);
  }
  {
    std::lock_guard<std::mutex> lock(registry().mutex);
    auto& entry = registry().domains[domain_id];
    if (entry.second == 0 && !config_xml.empty()) {
      dds_entity_t d = dds_create_domain(domain_id, config_xml.c_str());
      // A domain someone else created in this process (e.g. by a raw participant) is reused.
      entry.first = (d == DDS_RETCODE_PRECONDITION_NOT_MET) ? 0 : check(d, "dds_create_domain");
    }
    ++entry.second;
  }
  try {
    participant_ = Entity(check(dds_create_participant(domain_id, nullptr, nullptr),
                                "dds_create_participant"));
    if (!service.empty()) {
      publisher_ = Entity(create_in_partition(participant_.handle(), service, true));
      subscriber_ = Entity(create_in_partition(participant_.handle(), service, false));
    }
  } catch (...) {
    publisher_ = Entity();
    subscriber_ = Entity();
    participant_ = Entity();
    std::lock_guard<std::mutex> lock(registry().mutex);
    auto& entry = registry().domains[domain_id];
    if (--entry.second == 0 && entry.first > 0) dds_delete(entry.first);
    if (entry.second == 0) registry().domains.erase(domain_id);
    throw;
  }
}

Participant::~Participant() {
  publisher_ = Entity();
  subscriber_ = Entity();
  participant_ = Entity();
  std::lock_guard<std::mutex> lock(registry().mutex);
  auto& entry = registry().domains[domain_id_];
  if (--entry.second == 0) {
    if (entry.first > 0) dds_delete(entry.first);
    registry().domains.erase(domain_id_);
  }
}

std::string Participant::where() const { return place_text(domain_id_, service_); }

// Without a service name both scopes are the default partition: the participant is the parent,
// and Cyclone gives each endpoint an implicit publisher or subscriber without partitions.
dds_entity_t Participant::publisher(Scope scope) const {
  return scope == Scope::Service && publisher_.handle() > 0 ? publisher_.handle() : participant_.handle();
}

dds_entity_t Participant::subscriber(Scope scope) const {
  return scope == Scope::Service && subscriber_.handle() > 0 ? subscriber_.handle() : participant_.handle();
}

dds_qos_t* make_qos(Qos profile) {
  dds_qos_t* qos = dds_create_qos();
  switch (profile) {
    case Qos::Reliable:
      // A write blocks at most this long on a full history (a reader that stopped acknowledging),
      // then fails: callers answer the request with an error instead of stalling.
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case Qos::Latest:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case Qos::Heartbeat:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case Qos::SensorData:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case Qos::RosDefault:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case Qos::RosTf:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
      break;
    case Qos::RosStatic:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
  return qos;
}

uint32_t matched_count(dds_entity_t endpoint, bool is_writer) {
  if (is_writer) {
    dds_publication_matched_status_t s;
    check(dds_get_publication_matched_status(endpoint, &s), "dds_get_publication_matched_status");
    return s.current_count;
  }
  dds_subscription_matched_status_t s;
  check(dds_get_subscription_matched_status(endpoint, &s), "dds_get_subscription_matched_status");
  return s.current_count;
}

ParticipantKey Participant::key() const {
  dds_guid_t guid;
  check(dds_get_guid(participant_.handle(), &guid), "dds_get_guid");
  ParticipantKey key;
  std::memcpy(key.data(), guid.v, key.size());
  return key;
}

std::optional<ParticipantKey> writer_participant(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* w = dds_get_matched_publication_data(reader, publication);
  if (!w) return std::nullopt;
  ParticipantKey key;
  std::memcpy(key.data(), w->participant_key.v, key.size());
  dds_builtintopic_free_endpoint(w);
  return key;
}

bool reaches_participant(dds_entity_t writer, const ParticipantKey& participant) {
  constexpr size_t kMaxReaders = 256;
  std::vector<dds_instance_handle_t> handles(kMaxReaders);
  const dds_return_t n = dds_get_matched_subscriptions(writer, handles.data(), handles.size());
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, static_cast<dds_return_t>(handles.size())); ++i) {
    dds_builtintopic_endpoint_t* r = dds_get_matched_subscription_data(writer, handles[i]);
    if (!r) continue;
    const bool same = std::memcmp(r->participant_key.v, participant.data(), participant.size()) == 0;
    dds_builtintopic_free_endpoint(r);
    if (same) return true;
  }
  return false;
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.handle()), "dds_create_waitset")),
      guard_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {
  attach_condition(guard_.handle());
}

void WaitSet::attach_condition(dds_entity_t condition) {
  check(dds_waitset_attach(waitset_.handle(), condition, condition), "dds_waitset_attach");
}

bool WaitSet::wait(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[8];
  dds_return_t n = dds_waitset_wait(waitset_.handle(), triggered, 8, DDS_MSECS(timeout.count()));
  check(n, "dds_waitset_wait");
  for (dds_return_t i = 0; i < n && i < 8; ++i) {
    if (triggered[i] == guard_.handle()) dds_set_guardcondition(guard_.handle(), false);
  }
  return n > 0;
}

void WaitSet::wake() { dds_set_guardcondition(guard_.handle(), true); }

}  // namespace graspd::dds
