#pragma once
/// @file
/// What the published-wire tests speak with, as a third-party client would: Cyclone's C API and
/// the frozen copies' generated types, nothing of graspd's. IDL texts compared without comments,
/// a child process (graspd), a participant with the QoS the IDL documents, and sample helpers.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>

namespace wire_client {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

/// The domain of the published-wire tests: their graspd and every peer of theirs.
constexpr dds_domainid_t kDomain = 190;

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool eventually(const std::function<bool()>& done, std::chrono::seconds timeout = 30s) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// ---- what IDL declares, compared without comments ----

/// Every `[@final] struct NAME { ... };` and `enum NAME { ... };` of an IDL text, its comments
/// removed and its white space made single: name -> declaration.
inline std::map<std::string, std::string> declarations(std::string idl) {
  idl = std::regex_replace(idl, std::regex("//[^\n]*"), "");
  std::map<std::string, std::string> out;
  const std::regex decl(R"(((?:@\w+\s+)*)(struct|enum)\s+(\w+)\s*\{([^}]*)\})");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), decl); it != std::sregex_iterator(); ++it) {
    std::string text = (*it)[0].str();
    text = std::regex_replace(text, std::regex(R"(\s+)"), " ");
    text = std::regex_replace(text, std::regex(R"(\s*([{};,<>\[\]])\s*)"), "$1");
    out[(*it)[3].str()] = text;
  }
  return out;
}

/// The text of module v1 of graspd.idl, without its sim module and without module v2.
inline std::string v1_module(const std::string& idl) {
  std::string v1 = idl.substr(0, idl.find("module v2"));
  const auto sim = v1.find("module sim");
  return sim == std::string::npos ? v1 : v1.substr(0, sim);
}

/// The text of module `name` (v2, v3, ...) of an IDL text: from "module NAME {" to its closing
/// "};  // module NAME"; empty where there is none.
inline std::string module_text(const std::string& idl, const std::string& name) {
  const auto begin = idl.find("module " + name + " {");
  if (begin == std::string::npos) return {};
  const std::string end_mark = "};  // module " + name;
  const auto end = idl.find(end_mark, begin);
  return idl.substr(begin, end == std::string::npos ? std::string::npos : end - begin + end_mark.size());
}

// ---- a child process ----

class Process {
 public:
  Process(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv{const_cast<char*>(exe.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 500; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(10ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

 private:
  pid_t pid_ = -1;
};

// ---- a DDS participant with nothing of graspd in it ----

/// The QoS graspd's IDL header documents for its public topics.
enum class Qos { Reliable, Latest, RosSensor, RosReliable, RosLatched };

inline dds_qos_t* make_qos(Qos q) {
  dds_qos_t* qos = dds_create_qos();
  switch (q) {
    case Qos::Reliable:  // RELIABLE, KEEP_ALL, VOLATILE
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
      break;
    case Qos::Latest:  // RELIABLE, KEEP_LAST 1, TRANSIENT_LOCAL
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case Qos::RosSensor:  // ROS 2's sensor-data profile
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
      break;
    case Qos::RosReliable:  // ROS 2's default profile
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
      break;
    case Qos::RosLatched:  // a static transform broadcaster
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
  return qos;
}

class Peer {
 public:
  Peer() : participant_(dds_create_participant(kDomain, nullptr, nullptr)) {}
  ~Peer() { dds_delete(participant_); }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  dds_entity_t writer(const dds_topic_descriptor_t* type, const char* topic, Qos q) {
    return endpoint(type, topic, q, true);
  }
  dds_entity_t reader(const dds_topic_descriptor_t* type, const char* topic, Qos q) {
    return endpoint(type, topic, q, false);
  }
  bool ok() const { return participant_ > 0; }

 private:
  dds_entity_t endpoint(const dds_topic_descriptor_t* type, const char* topic, Qos q, bool is_writer) {
    const dds_entity_t t = dds_create_topic(participant_, type, topic, nullptr, nullptr);
    EXPECT_GT(t, 0) << topic << ": " << dds_strretcode(t);
    dds_qos_t* qos = make_qos(q);
    const dds_entity_t e =
        is_writer ? dds_create_writer(participant_, t, qos, nullptr) : dds_create_reader(participant_, t, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(e, 0) << topic << ": " << dds_strretcode(e);
    return e;
  }
  dds_entity_t participant_;
};

inline uint32_t matched(dds_entity_t e, bool is_writer) {
  if (is_writer) {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(e, &s);
    return s.current_count;
  }
  dds_subscription_matched_status_t s{};
  dds_get_subscription_matched_status(e, &s);
  return s.current_count;
}

inline uint32_t incompatible(dds_entity_t e, bool is_writer) {
  if (is_writer) {
    dds_offered_incompatible_qos_status_t s{};
    dds_get_offered_incompatible_qos_status(e, &s);
    return s.total_count;
  }
  dds_requested_incompatible_qos_status_t s{};
  dds_get_requested_incompatible_qos_status(e, &s);
  return s.total_count;
}

/// Takes every sample of `reader` and calls fn on each valid one (on loan).
template <class T, class Fn>
inline void take_each(dds_entity_t reader, Fn&& fn) {
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  dds_return_t n;
  while ((n = dds_take(reader, samples, infos, 16, 16)) > 0) {
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) fn(*static_cast<const T*>(samples[i]));
    dds_return_loan(reader, samples, n);
  }
}

template <class Seq, class V>
inline void lend(Seq& seq, const V* data, size_t n) {
  seq._buffer = const_cast<V*>(data);
  seq._length = seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}

}  // namespace wire_client
