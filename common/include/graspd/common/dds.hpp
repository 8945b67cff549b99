#pragma once
/// @file
/// A small RAII layer over the Cyclone DDS C API: every entity is deleted with its owner, samples
/// are taken on loan and returned before the call ends, and QoS comes from named profiles.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <dds/dds.h>

#include "graspd/common/wire.hpp"

namespace graspd::dds {

/// A DDS call failed; the message names the call and Cyclone's return code.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Error when rc is a negative Cyclone return code.
dds_return_t check(dds_return_t rc, const char* what);

/// Owns one DDS entity handle; deleting it deletes its children (Cyclone semantics).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  /// The raw handle, for calls this layer does not wrap.
  dds_entity_t handle() const { return handle_; }

 private:
  void reset();
  dds_entity_t handle_ = 0;
};

/// Named QoS profiles; every topic of graspd uses one of these (see idl/graspd.idl).
enum class Qos {
  Reliable,    ///< RELIABLE, KEEP_ALL, VOLATILE: requests and results, never overwritten
  Latest,      ///< RELIABLE, KEEP_LAST 1, TRANSIENT_LOCAL: state a late joiner needs (status)
  Heartbeat,   ///< BEST_EFFORT, KEEP_LAST 1, VOLATILE: liveness
  SensorData,  ///< BEST_EFFORT, KEEP_LAST 5, VOLATILE: matches ROS 2 sensor-data writers
  RosDefault,  ///< RELIABLE, KEEP_LAST 10, VOLATILE: ROS 2's default publisher QoS (results to ROS)
  RosStatic,   ///< RELIABLE, KEEP_LAST 100, TRANSIENT_LOCAL: reads rt/tf_static (latched broadcasters)
  RosTf,       ///< BEST_EFFORT, KEEP_LAST 100, VOLATILE: reads rt/tf, which every broadcaster of a robot
               ///< shares (one unkeyed instance): deep like tf2_ros's listener, so a burst of one
               ///< broadcaster never overwrites another's transforms before they are read
};

/// Whose a topic is. graspd's own topics belong to one service: several daemons (two robots, a
/// standby) share a domain, each with its own service name, and a daemon, its workers and its
/// clients see only the endpoints of their service (the name is the DDS partition of every
/// publisher and subscriber). ROS 2 topics (rt/...) belong to the whole domain: ROS 2 nodes use
/// the default partition (docs/dds.md "Service names").
enum class Scope {
  Service,  ///< in the participant's service partition (the default partition when it has none)
  Domain,   ///< in the default partition, whatever the participant's service
};

/// Whose samples a reader takes.
enum class Senders {
  Anyone,      ///< every matched writer's, this participant's own included
  OthersOnly,  ///< other participants' only: Cyclone's ignorelocal (DDS_IGNORELOCAL_PARTICIPANT)
};

/// A participant's GUID, as discovery names it: which participant an endpoint is of.
using ParticipantKey = std::array<unsigned char, 16>;

/// A domain participant. The domain is created from the given Cyclone XML (or CYCLONEDDS_URI
/// when that is set) the first time a participant of the process joins it.
class Participant {
 public:
  /// @param domain_id DDS domain id
  /// @param config_xml Cyclone XML configuration text; empty = Cyclone's defaults / CYCLONEDDS_URI
  /// @param service the service whose topics this participant reads and writes (Scope::Service);
  ///        empty = the default partition, the unnamed service
  /// @throws Error when `service` is not a valid service name (graspd::service_name_error)
  explicit Participant(uint32_t domain_id, const std::string& config_xml = "", const std::string& service = "");
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_.handle(); }
  /// This participant's GUID, as its peers' discovery data names it.
  ParticipantKey key() const;
  uint32_t domain_id() const { return domain_id_; }
  /// The service name ("" for the unnamed service).
  const std::string& service() const { return service_; }
  /// "domain 7" or "domain 7, service robot-a": where this participant is, for messages.
  std::string where() const;
  /// The parent of a writer (a publisher) or of a reader (a subscriber) of a topic of `scope`.
  dds_entity_t publisher(Scope scope) const;
  dds_entity_t subscriber(Scope scope) const;

 private:
  uint32_t domain_id_;
  std::string service_;
  Entity participant_;
  Entity publisher_;   // in the service partition; none for the unnamed service
  Entity subscriber_;
};

/// Creates a QoS object for a profile; the caller owns it (dds_delete_qos).
dds_qos_t* make_qos(Qos profile);

/// A topic of generated type T; its writers and readers are in the partition of its scope.
template <class T>
class Topic {
 public:
  Topic(const Participant& participant, const std::string& name, Scope scope = Scope::Service)
      : entity_(check(dds_create_topic(participant.handle(), wire::TopicTraits<T>::descriptor(),
                                       name.c_str(), nullptr, nullptr),
                      "dds_create_topic")),
        name_(name),
        scope_(scope) {}
  dds_entity_t handle() const { return entity_.handle(); }
  const std::string& name() const { return name_; }
  Scope scope() const { return scope_; }

 private:
  Entity entity_;
  std::string name_;
  Scope scope_;
};

/// Number of readers (for a writer) or writers (for a reader) currently matched.
uint32_t matched_count(dds_entity_t endpoint, bool is_writer);

/// The participant of the matched writer `publication` of a reader (a sample's
/// publication_handle); none when that writer is no longer matched.
std::optional<ParticipantKey> writer_participant(dds_entity_t reader, dds_instance_handle_t publication);

/// Whether a writer is matched by at least one reader of the participant. Discovery is not
/// symmetric: a peer can see our reader (and send to it) before our writer sees the peer's reader,
/// and a VOLATILE sample written in between never reaches that reader.
bool reaches_participant(dds_entity_t writer, const ParticipantKey& participant);

/// One endpoint of a topic, in one place: the topic's name and scope, the QoS profile, and what the
/// profile leaves to the endpoint (a writer's history for a reader that has not acknowledged, a
/// reader's senders). graspd's own endpoints are listed in endpoints.hpp.
struct EndpointSpec {
  std::string topic;
  Qos qos = Qos::Reliable;
  Scope scope = Scope::Service;
  int keep_last = 0;                  ///< writers: > 0 keeps only the newest samples (see Writer)
  Senders senders = Senders::Anyone;  ///< readers
};

/// A typed data writer.
template <class T>
class Writer {
 public:
  /// A writer that owns its topic.
  Writer(const Participant& participant, const EndpointSpec& spec)
      : topic_(std::in_place, participant, spec.topic, spec.scope) {
    create(participant, *topic_, spec.qos, spec.keep_last);
  }
  /// @param keep_last > 0: keep only the newest `keep_last` samples for a reader that has not
  ///        acknowledged them (KEEP_LAST instead of the profile's history), so that a reader that
  ///        stops acknowledging never blocks a write; 0: the profile's history
  Writer(const Participant& participant, const Topic<T>& topic, Qos profile, int keep_last = 0) {
    create(participant, topic, profile, keep_last);
  }
  /// Publishes one sample (Cyclone serialises it; the sample's memory stays the caller's).
  void write(const T& sample) const { check(dds_write(entity_.handle(), &sample), "dds_write"); }
  /// Readers matched right now.
  uint32_t matched() const { return matched_count(entity_.handle(), true); }
  /// Whether a reader of `participant` is matched (see reaches_participant).
  bool reaches(const ParticipantKey& participant) const { return reaches_participant(entity_.handle(), participant); }
  dds_entity_t handle() const { return entity_.handle(); }

 private:
  void create(const Participant& participant, const Topic<T>& topic, Qos profile, int keep_last) {
    dds_qos_t* qos = make_qos(profile);
    if (keep_last > 0) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, keep_last);
    dds_entity_t w = dds_create_writer(participant.publisher(topic.scope()), topic.handle(), qos, nullptr);
    dds_delete_qos(qos);
    entity_ = Entity(check(w, "dds_create_writer"));
  }

  std::optional<Topic<T>> topic_;  ///< its own, when made from an EndpointSpec (outlives entity_)
  Entity entity_;
};

/// A typed data reader with a read condition that a WaitSet can wait on.
template <class T>
class Reader {
 public:
  /// A reader that owns its topic.
  Reader(const Participant& participant, const EndpointSpec& spec)
      : topic_(std::in_place, participant, spec.topic, spec.scope) {
    create(participant, *topic_, spec.qos, spec.senders);
  }
  Reader(const Participant& participant, const Topic<T>& topic, Qos profile, Senders senders = Senders::Anyone) {
    create(participant, topic, profile, senders);
  }

  /// Takes every available sample on loan, calls fn(const T&) for each valid one, returns the
  /// loan. fn must not keep references into the sample. Returns the number of valid samples.
  template <class Fn>
  size_t take_each(Fn&& fn) {
    return take_with_info([&](const T& sample, const dds_sample_info_t&) { fn(sample); });
  }

  /// As take_each, with the participant of each sample's writer: fn(const T&,
  /// std::optional<ParticipantKey>), none when that writer is no longer matched.
  template <class Fn>
  size_t take_each_with_sender(Fn&& fn) {
    return take_with_info([&](const T& sample, const dds_sample_info_t& info) {
      fn(sample, writer_participant(entity_.handle(), info.publication_handle));
    });
  }

  /// Writers matched right now.
  uint32_t matched() const { return matched_count(entity_.handle(), false); }
  dds_entity_t handle() const { return entity_.handle(); }
  /// The read condition (triggered while samples are available).
  dds_entity_t condition() const { return condition_.handle(); }

 private:
  template <class Fn>
  size_t take_with_info(Fn&& fn) {
    constexpr size_t kBatch = 16;
    size_t total = 0;
    while (true) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      dds_return_t n = dds_take(entity_.handle(), samples, infos, kBatch, kBatch);
      if (n <= 0) break;
      LoanGuard guard{entity_.handle(), samples, n};
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          fn(*static_cast<const T*>(samples[i]), infos[i]);
          ++total;
        }
      }
      if (static_cast<size_t>(n) < kBatch) break;
    }
    return total;
  }

  void create(const Participant& participant, const Topic<T>& topic, Qos profile, Senders senders) {
    dds_qos_t* qos = make_qos(profile);
    if (senders == Senders::OthersOnly) dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
    dds_entity_t r = dds_create_reader(participant.subscriber(topic.scope()), topic.handle(), qos, nullptr);
    dds_delete_qos(qos);
    entity_ = Entity(check(r, "dds_create_reader"));
    condition_ = Entity(check(dds_create_readcondition(entity_.handle(), DDS_ANY_STATE),
                              "dds_create_readcondition"));
  }

  struct LoanGuard {
    dds_entity_t reader;
    void** samples;
    dds_return_t n;
    ~LoanGuard() { dds_return_loan(reader, samples, n); }
  };
  std::optional<Topic<T>> topic_;  ///< its own, when made from an EndpointSpec (outlives entity_)
  Entity entity_;
  Entity condition_;
};

/// Waits on read conditions and a guard condition that another thread (or a signal handler via
/// a self-pipe-free trigger) can raise to wake the waiter.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  /// Attaches a reader's read condition.
  template <class T>
  void attach(const Reader<T>& reader) {
    attach_condition(reader.condition());
  }
  /// Blocks until a condition triggers or the timeout passes; false on timeout.
  bool wait(std::chrono::milliseconds timeout);
  /// Wakes a blocked wait() (safe from any thread).
  void wake();

 private:
  void attach_condition(dds_entity_t condition);
  Entity waitset_;
  Entity guard_;
};

}  // namespace graspd::dds
