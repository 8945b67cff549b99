// Service names (dds::Scope): the endpoints of a participant with a service name match only the
// endpoints of the same service, on real Cyclone participants; ROS 2 topics match across services.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "graspd/common/dds.hpp"
#include "graspd/common/runtime.hpp"
#include "graspd/testing/eventually.hpp"

namespace graspd::dds {
namespace {

constexpr uint32_t kDomain = 133;  // this test's own: no other test uses it

using Sample = graspd_v1_Heartbeat;

/// One participant's writer and reader of one topic.
struct Side {
  Side(const std::string& service, const std::string& topic_name, Scope scope)
      : participant(kDomain, "", service),
        topic(participant, topic_name, scope),
        writer(participant, topic, Qos::Reliable),
        reader(participant, topic, Qos::Reliable) {}
  Participant participant;
  Topic<Sample> topic;
  Writer<Sample> writer;
  Reader<Sample> reader;
};

/// Waits until `done` or 10 s.
bool eventually(const std::function<bool()>& done) {
  return testing::eventually(done, std::chrono::seconds(10), std::chrono::milliseconds(10));
}

/// The workers named in the samples `reader` holds, in order ("" when none).
std::string taken(Reader<Sample>& reader) {
  std::string names;
  reader.take_each([&](const Sample& s) { names += std::string(names.empty() ? "" : ",") + s.worker; });
  return names;
}

void send(const Side& side, std::string name) {
  std::string empty;
  Sample s{};
  s.worker = name.data();
  s.host = empty.data();
  s.proposer = empty.data();
  s.model = empty.data();
  side.writer.write(s);
}

TEST(ServiceName, IsLettersDigitsAndDashUnderscoreDot) {
  EXPECT_EQ(graspd::service_name_error("robot-a"), "");
  EXPECT_EQ(graspd::service_name_error("Robot_2.standby"), "");
  EXPECT_EQ(graspd::service_name_error(std::string(64, 'x')), "");
  EXPECT_NE(graspd::service_name_error(""), "");
  EXPECT_NE(graspd::service_name_error(std::string(65, 'x')), "");
  // DDS partition wildcards would make one service's endpoints match others'.
  for (const char* bad : {"robot*", "robot?", "robot[ab]", "robot a", "robot/a", "robot\\a", "r\xc3\xb6"}) {
    EXPECT_NE(graspd::service_name_error(bad), "") << bad;
  }
  EXPECT_NE(graspd::service_name_error("robot*").find("robot*"), std::string::npos) << "the message names the bad name";
  EXPECT_THROW(Participant(kDomain, "", "robot*"), Error);
}

TEST(ServiceName, EndpointsMatchOnlyThoseOfTheirOwnService) {
  const std::string name = "test/service_partition";
  Side a("robot-a", name, Scope::Service);
  Side a2("robot-a", name, Scope::Service);
  Side b("robot-b", name, Scope::Service);
  Side unnamed("", name, Scope::Service);
  EXPECT_EQ(a.participant.where(), "domain 133, service robot-a");
  EXPECT_EQ(unnamed.participant.where(), "domain 133");

  // Each writer matches its own reader and the other participant's of its service. The processes'
  // endpoints are all local, so by the time a writer sees its service's readers it has seen every
  // reader it will ever match.
  ASSERT_TRUE(eventually([&] { return a.writer.matched() == 2 && a2.writer.matched() == 2; }));
  EXPECT_EQ(b.writer.matched(), 1u);
  EXPECT_EQ(unnamed.writer.matched(), 1u);
  EXPECT_EQ(b.reader.matched(), 1u);

  send(a, "from-a");
  send(b, "from-b");
  send(unnamed, "from-unnamed");
  ASSERT_TRUE(eventually([&] { return a2.reader.matched() == 2; }));
  std::string at_a2, at_b, at_unnamed;
  ASSERT_TRUE(eventually([&] {
    at_a2 += taken(a2.reader);
    at_b += taken(b.reader);
    at_unnamed += taken(unnamed.reader);
    return !at_a2.empty() && !at_b.empty() && !at_unnamed.empty();
  }));
  EXPECT_EQ(at_a2, "from-a");
  EXPECT_EQ(at_b, "from-b");
  EXPECT_EQ(at_unnamed, "from-unnamed");
}

TEST(ServiceName, DomainTopicsMatchWhateverTheService) {
  // ROS 2 topics: a ROS 2 node has no service name, and every daemon's front end must reach it.
  const std::string name = "rt/test/service_partition";
  Side a("robot-a", name, Scope::Domain);
  Side b("robot-b", name, Scope::Domain);
  Side ros("", name, Scope::Service);
  ASSERT_TRUE(eventually([&] {
    return a.writer.matched() == 3 && b.writer.matched() == 3 && ros.writer.matched() == 3;
  }));
  send(ros, "from-ros");
  std::string at_a, at_b;
  ASSERT_TRUE(eventually([&] {
    at_a += taken(a.reader);
    at_b += taken(b.reader);
    return !at_a.empty() && !at_b.empty();
  }));
  EXPECT_EQ(at_a, "from-ros");
  EXPECT_EQ(at_b, "from-ros");
}

// The daemon's check for a second daemon of its service reads the daemons' places with
// Senders::OthersOnly: its own places must never count as another daemon's.
TEST(ReaderSenders, OthersOnlyTakesNothingOfItsOwnParticipant) {
  const std::string name = "test/reader_senders";
  Side own("robot-a", name, Scope::Service);
  Side other("robot-a", name, Scope::Service);
  Reader<Sample> others_only(own.participant, own.topic, Qos::Reliable, Senders::OthersOnly);
  ASSERT_TRUE(eventually([&] { return own.reader.matched() == 2 && others_only.matched() == 1; }));
  send(own, "own");
  send(other, "other");
  std::string at_own, at_others_only;
  ASSERT_TRUE(eventually([&] {
    at_own += taken(own.reader);
    at_others_only += taken(others_only);
    return at_own.find("own") != std::string::npos && at_own.find("other") != std::string::npos &&
           !at_others_only.empty();
  }));
  // Cyclone delivers a write to every local reader in the write call: "own" reached own.reader
  // and, had it been let through, others_only at the same time.
  at_others_only += taken(others_only);
  EXPECT_EQ(at_others_only, "other");
}

}  // namespace
}  // namespace graspd::dds
