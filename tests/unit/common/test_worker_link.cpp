#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "graspd/common/runtime.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/service/config.hpp"

namespace graspd {
namespace {

constexpr uint32_t kDomain = 130;  // this test's own: no other test uses it

// The daemon reads heartbeats between other work; when it is busy (a 600 KB ROS 2 image, a slow
// ASan build) several arrive before it reads. Each worker's latest must still be there, or a
// healthy worker looks silent and is killed.
TEST(WorkerLink, EachWorkersLatestHeartbeatWaitsForABusyReader) {
  dds::Participant participant(kDomain);
  dds::Topic<graspd_v1_Heartbeat> topic(participant, topics::kHeartbeat);
  dds::Reader<graspd_v1_Heartbeat> daemon_side(participant, topic, dds::Qos::Heartbeat);

  std::vector<std::string> names;
  std::vector<std::unique_ptr<WorkerLink>> links;
  for (Worker w : kWorkers) {
    names.push_back(to_string(w));
    links.push_back(std::make_unique<WorkerLink>(participant, w, ServiceConfig{}.heartbeat_period_s));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (daemon_side.matched() < names.size() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(daemon_side.matched(), names.size());

  for (size_t i = 0; i < links.size(); ++i) {
    // The inference worker names its proposer and its model, each in a field of its own.
    if (kWorkers[i] == Worker::Inference) {
      links[i]->start_heartbeats([] { return true; }, "gpnet", "gpnet.onnx");
    } else {
      links[i]->start_heartbeats([] { return true; });
    }
  }
  // Several heartbeat periods pass without a read, as in a busy daemon loop.
  std::this_thread::sleep_for(std::chrono::duration<double>(4 * ServiceConfig{}.heartbeat_period_s));
  for (auto& link : links) link->stop_heartbeats();

  std::set<std::string> heard;
  std::set<uint64_t> instances;
  daemon_side.take_each([&](const graspd_v1_Heartbeat& h) {
    heard.insert(h.worker);
    EXPECT_TRUE(h.connected);
    // Who sent it, so that a daemon can tell a worker that joined from another host from its own.
    EXPECT_EQ(std::string(h.host), host_name());
    EXPECT_EQ(h.pid, static_cast<int32_t>(getpid()));
    EXPECT_NE(h.instance, 0u);
    const bool inference = std::string(h.worker) == to_string(Worker::Inference);
    EXPECT_EQ(std::string(h.proposer), inference ? "gpnet" : "");
    EXPECT_EQ(std::string(h.model), inference ? "gpnet.onnx" : "");
    instances.insert(h.instance);
  });
  EXPECT_EQ(heard, std::set<std::string>(names.begin(), names.end()));
  EXPECT_EQ(instances.size(), names.size()) << "each link draws an instance of its own";
}

}  // namespace
}  // namespace graspd
