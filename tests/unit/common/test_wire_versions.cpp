// What a v1 reader is told of a v2 answer, and which peers graspd tells it cannot match.
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "graspd/common/dds.hpp"
#include "graspd/common/peer_mismatch.hpp"
#include "graspd/common/wire.hpp"

namespace graspd {
namespace {

constexpr uint32_t kDomain = 191;  // this test's own: no other test uses it

// v1's ResultStatus is published without "skipped": a skipped answer is "unavailable" to a v1
// reader, and everything else of the answer is the same.
TEST(WireVersions, AV1ReaderIsToldASkippedAnswerAsUnavailable) {
  EXPECT_EQ(wire::to_v1(graspd_v2_STATUS_SKIPPED), graspd_v1_STATUS_UNAVAILABLE);
  EXPECT_EQ(wire::to_v1(graspd_v2_STATUS_OK), graspd_v1_STATUS_OK);
  EXPECT_EQ(wire::to_v1(graspd_v2_STATUS_INTERNAL_ERROR), graspd_v1_STATUS_INTERNAL_ERROR);
  EXPECT_STREQ(wire::result_status_name(graspd_v2_STATUS_SKIPPED), "skipped");

  graspd_v1_Grasp grasps[2]{};
  grasps[1].width = 0.03;
  graspd_v1_ArmPlanResult plans{};
  graspd_v3_GraspChoice choices[2]{{3, 0.5, true}, {0, 0, false}};
  const std::string message = "skipped: replaced by request 7";
  graspd_v3_GraspResult r{};
  r.request_id = 6;
  r.status = graspd_v2_STATUS_SKIPPED;
  r.message = wire::lend(message);
  wire::lend(r.grasps, grasps, 2);
  wire::lend(r.choices, choices, 2);
  wire::lend(r.arm, &plans, 1);
  const graspd_v1_GraspResult v1 = wire::to_v1(r);
  EXPECT_EQ(v1.request_id, 6u);
  EXPECT_EQ(v1.status, graspd_v1_STATUS_UNAVAILABLE);
  EXPECT_STREQ(v1.message, "skipped: replaced by request 7");
  ASSERT_EQ(v1.grasps._length, 2u);
  EXPECT_DOUBLE_EQ(v1.grasps._buffer[1].width, 0.03);
  EXPECT_FALSE(v1.grasps._release);
  // v2 says "skipped" and carries the arm plans; v3's choices and notes it has no room for.
  const graspd_v2_GraspResult v2 = wire::to_v2(r);
  EXPECT_EQ(v2.status, graspd_v2_STATUS_SKIPPED);
  ASSERT_EQ(v2.grasps._length, 2u);
  EXPECT_EQ(v2.arm._length, 1u);
  EXPECT_FALSE(v2.arm._release);
  EXPECT_FALSE(v2.grasps._release);
}

// A reader that asks for more than a writer offers never matches it; the writer's side is told
// who, on which topic and why, once.
TEST(WireVersions, APeerThatCannotMatchIsReportedOnceWithTopicAndReason) {
  dds::Participant graspd(kDomain);
  dds::Participant peer(kDomain);
  dds::MismatchWatch watch(graspd);
  dds::Topic<graspd_v1_GraspResult> ours(graspd, "graspd/v1/grasp_result");
  dds::Writer<graspd_v1_GraspResult> writer(graspd, ours, dds::Qos::Reliable);  // volatile
  dds::Topic<graspd_v1_GraspResult> theirs(peer, "graspd/v1/grasp_result");
  dds::Reader<graspd_v1_GraspResult> transient(peer, theirs, dds::Qos::Latest);  // asks for transient-local
  dds::Reader<graspd_v1_GraspResult> fine(peer, theirs, dds::Qos::Reliable);

  std::vector<dds::PeerMismatch> found;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (found.empty() && std::chrono::steady_clock::now() < deadline) {
    for (auto& m : watch.poll()) found.push_back(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(found.size(), 1u) << "the compatible reader is not a mismatch, the transient-local one is";
  EXPECT_EQ(found[0].topic, "graspd/v1/grasp_result");
  EXPECT_FALSE(found[0].peer_is_writer);
  EXPECT_NE(found[0].reason.find("durability"), std::string::npos) << found[0].reason;
  EXPECT_NE(found[0].peer.find("pid " + std::to_string(getpid())), std::string::npos) << found[0].peer;
  EXPECT_EQ(writer.matched(), 1u);

  // A second reader of the same peer on the same topic: still the same peer and topic, not again.
  dds::Reader<graspd_v1_GraspResult> again(peer, theirs, dds::Qos::Latest);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(watch.poll().empty());
}

}  // namespace
}  // namespace graspd
