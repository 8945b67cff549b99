// Which participant wrote a sample, and which participants a writer reaches, on real Cyclone
// participants: what lets graspd answer a client only once the answer can reach it.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "graspd/common/dds.hpp"
#include "graspd/testing/eventually.hpp"

namespace graspd::dds {
namespace {

constexpr uint32_t kDomain = 135;  // this test's own: no other test uses it

using Sample = graspd_v1_Heartbeat;

/// Waits until `done` or 10 s.
bool eventually(const std::function<bool()>& done) {
  return testing::eventually(done, std::chrono::seconds(10), std::chrono::milliseconds(10));
}

TEST(DdsSenders, AWriterReachesTheParticipantsOfItsMatchedReadersAndASampleNamesItsWriters) {
  Participant writing(kDomain), reading(kDomain), bystander(kDomain);
  const std::string name = "test/dds_senders";
  Topic<Sample> writing_topic(writing, name), reading_topic(reading, name), bystander_topic(bystander, name);
  Writer<Sample> writer(writing, writing_topic, Qos::Reliable);
  auto reader = std::make_unique<Reader<Sample>>(reading, reading_topic, Qos::Reliable);
  ASSERT_NE(writing.key(), reading.key());

  ASSERT_TRUE(eventually([&] { return writer.reaches(reading.key()); }));
  EXPECT_FALSE(writer.reaches(writing.key())) << "no reader of its own participant";
  EXPECT_FALSE(writer.reaches(bystander.key())) << "the bystander has no reader";

  std::string empty;
  Sample s{};
  s.worker = empty.data();
  s.host = empty.data();
  s.proposer = empty.data();
  s.model = empty.data();
  writer.write(s);
  std::optional<ParticipantKey> sender;
  size_t taken = 0;
  ASSERT_TRUE(eventually([&] {
    taken += reader->take_each_with_sender(
        [&](const Sample&, const std::optional<ParticipantKey>& from) { sender = from; });
    return taken > 0;
  }));
  ASSERT_TRUE(sender.has_value());
  EXPECT_EQ(*sender, writing.key());

  // A reader of the bystander is reached too once matched; a deleted reader no longer is.
  Reader<Sample> late(bystander, bystander_topic, Qos::Reliable);
  EXPECT_TRUE(eventually([&] { return writer.reaches(bystander.key()); }));
  reader.reset();
  EXPECT_TRUE(eventually([&] { return !writer.reaches(reading.key()); }));
  EXPECT_TRUE(writer.reaches(bystander.key()));
}

// An endpoint made from an EndpointSpec owns its topic: a writer and readers of one topic, two of
// them in the writer's own participant (as the daemon writes and reads the workers' places), each
// with the senders its spec names.
TEST(DdsEndpoints, EndpointsOwnTheirTopicAndKeepTheirSpecsSenders) {
  constexpr uint32_t kEndpointsDomain = 193;  // this test's own: no other test uses it
  Participant own(kEndpointsDomain), other(kEndpointsDomain);
  const std::string name = "test/dds_endpoints";
  Writer<Sample> writer(own, EndpointSpec{name, Qos::Latest});
  Reader<Sample> same_participant(own, EndpointSpec{name, Qos::Latest});
  Reader<Sample> others_only_here(own, EndpointSpec{name, Qos::Latest, Scope::Service, 0, Senders::OthersOnly});
  Reader<Sample> elsewhere(other, EndpointSpec{name, Qos::Latest, Scope::Service, 0, Senders::OthersOnly});
  ASSERT_TRUE(eventually([&] { return writer.reaches(other.key()) && same_participant.matched() > 0; }));
  std::string empty;
  Sample s{};
  s.worker = empty.data();
  s.host = empty.data();
  s.proposer = empty.data();
  s.model = empty.data();
  s.pid = 42;
  writer.write(s);
  int here = 0, there = 0;
  ASSERT_TRUE(eventually([&] {
    here += static_cast<int>(same_participant.take_each([](const Sample& x) { EXPECT_EQ(x.pid, 42); }));
    there += static_cast<int>(elsewhere.take_each([](const Sample& x) { EXPECT_EQ(x.pid, 42); }));
    return here == 1 && there == 1;
  }));
  EXPECT_EQ(others_only_here.take_each([](const Sample&) {}), 0u) << "its own participant's samples are not taken";
}

}  // namespace
}  // namespace graspd::dds
