// The Cyclone profiles shipped for a real network (deploy/cyclonedds-unicast.xml and
// -multicast.xml) are accepted by this machine's Cyclone DDS: an unknown element or a bad value
// makes dds_create_domain fail. Their interface ("eth0") and peers are those a user edits; here
// they are set to the loopback interface, which every machine has.
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "graspd/common/dds.hpp"

namespace graspd {
namespace {

std::string read_profile(const std::string& name) {
  std::ifstream in(std::string(GRASPD_SOURCE_DIR) + "/deploy/" + name);
  EXPECT_TRUE(in) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The profile as a user edits it for this host: its interface and peers on loopback.
std::string on_loopback(std::string xml) {
  xml = std::regex_replace(xml, std::regex("NetworkInterface name=\"eth0\""), "NetworkInterface name=\"lo\"");
  return std::regex_replace(xml, std::regex("Peer address=\"[0-9.]+\""), "Peer address=\"127.0.0.1\"");
}

TEST(CycloneProfiles, TheNetworkProfilesAreAcceptedByCyclone) {
  uint32_t domain = 131;  // 131 and 132: this test's own
  for (const char* name : {"cyclonedds-unicast.xml", "cyclonedds-multicast.xml"}) {
    const std::string xml = on_loopback(read_profile(name));
    ASSERT_NE(xml.find("name=\"lo\""), std::string::npos) << name << ": no NetworkInterface name=\"eth0\" to edit";
    try {
      dds::Participant participant(domain++, xml);
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
  }
}

// The tuning for 600 KB frames (docs/dds.md) is the same in every shipped profile.
TEST(CycloneProfiles, TheNetworkProfilesKeepTheTuningOfTheLoopbackOne) {
  const std::string loopback = read_profile("cyclonedds.xml");
  for (const char* name : {"cyclonedds-unicast.xml", "cyclonedds-multicast.xml"}) {
    const std::string xml = read_profile(name);
    for (const char* element : {"<MaxMessageSize>", "<FragmentSize>", "<LeaseDuration>", "<SocketReceiveBufferSize",
                                "<HeartbeatInterval>", "<WhcHigh>", "<WhcHighInit>", "<WhcAdaptive>"}) {
      const auto line_of = [&](const std::string& text) {
        const auto at = text.find(element);
        return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
      };
      EXPECT_FALSE(line_of(xml).empty()) << name << " has no " << element;
      EXPECT_EQ(line_of(xml), line_of(loopback)) << name << ": " << element;
    }
  }
}

}  // namespace
}  // namespace graspd
