// The grants of DDS Security (hx::security::roles(), docs/security.md):
// who may write the devices' commands and states, and the documents that
// `hx security init|add` sign.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "hx/core/security.h"
#include "hx/core/topics.h"

namespace hx::security {
namespace {

std::set<std::string> publishers_of(const std::string& topic, bool with_replay) {
  std::set<std::string> out;
  for (const Role& r : roles())
    if (may_publish(r, topic) && (with_replay || r.name != "replay")) out.insert(r.name);
  return out;
}

TEST(SecurityRoles, OnlyTheSolverCommandsTheStringsAndOnlyTheLookupTheGlove) {
  // Replay included: nobody else, ever.
  EXPECT_EQ(publishers_of("hx/cable/command", true), std::set<std::string>{"tension_solver"});
  EXPECT_EQ(publishers_of("hx/glove/command", true), std::set<std::string>{"lookup_service"});
}

TEST(SecurityRoles, OnlyTheGatewaysPublishTheDeviceStatesBesidesAReplay) {
  EXPECT_EQ(publishers_of("hx/cable/state", false), std::set<std::string>{"cable_gateway"});
  EXPECT_EQ(publishers_of("hx/glove/state", false), std::set<std::string>{"dexmo_gateway"});
}

TEST(SecurityRoles, EveryComponentPublishesItsStatusAndTheObserverWritesNothing) {
  for (const Role& r : roles()) {
    if (r.name == "observer" || r.name == "replay" || r.name == "operator") continue;  // tools, not components
    EXPECT_TRUE(may_publish(r, std::string(topics::kStatus.name))) << r.name;
  }
  const Role* observer = find_role("observer");
  ASSERT_NE(observer, nullptr);
  EXPECT_TRUE(observer->publishes.empty());
  for (const char* secret : {"hx/cable/command", "hx/glove/command"})
    EXPECT_EQ(std::count(observer->subscribes.begin(), observer->subscribes.end(), secret), 0) << secret;
}

TEST(SecurityRoles, ReplayMayPublishEveryRegisteredTopicButTheCommands) {
  const Role* replay = find_role("replay");
  ASSERT_NE(replay, nullptr);
  for (const TopicInfo& t : topic_registry()) {
    const std::string name(t.name);
    const bool command = name == "hx/cable/command" || name == "hx/glove/command";
    EXPECT_EQ(may_publish(*replay, name), !command) << name;
    // hx replay --compare reads the outputs of the component under test (and
    // its controls), but not its own position.
    EXPECT_EQ(may_subscribe(*replay, name), name != "hx/replay/state") << name;
  }
}

TEST(SecurityRoles, EveryTopicAComponentReadsHasAWriterRole) {
  for (const Role& r : roles())
    for (const std::string& topic : r.subscribes) {
      if (topic.find('*') != std::string::npos) continue;
      // A replay republishes what others wrote, but its own position only it writes.
      const bool replay_writes = topic.rfind("hx/replay/", 0) == 0;
      EXPECT_FALSE(publishers_of(topic, replay_writes).empty())
          << r.name << " reads " << topic << ", which nobody may write";
    }
}

TEST(SecurityRoles, TheGovernanceSignsOrEncryptsTheTopicsAndAdmitsNoStranger) {
  const std::string encrypted = governance_xml();
  const std::string signed_only = governance_xml(Protection::sign);
  EXPECT_NE(encrypted.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(signed_only.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(encrypted.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_EQ(signed_only.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(signed_only.find("<data_protection_kind>SIGN"), std::string::npos);
  // The default signs every submessage of the hx topics; payload does not.
  EXPECT_NE(encrypted.find("<metadata_protection_kind>SIGN"), std::string::npos);
  const std::string payload = governance_xml(parse_protection("payload"));
  EXPECT_EQ(payload.find("<metadata_protection_kind>SIGN"), std::string::npos);
  EXPECT_NE(payload.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_THROW(parse_protection("rot13"), std::invalid_argument);
}

TEST(SecurityRoles, ThePermissionsListExactlyTheRolesTopics) {
  const Role* solver = find_role("tension_solver");
  ASSERT_NE(solver, nullptr);
  const std::string xml =
      permissions_xml("tension_solver", "CN=tension_solver,O=hx lab", *solver, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(xml.find("<subject_name>CN=tension_solver,O=hx lab</subject_name>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  for (const std::string& t : solver->publishes) EXPECT_NE(xml.find("<topic>" + t + "</topic>"), std::string::npos) << t;
  EXPECT_EQ(xml.find("<topic>hx/glove/command</topic>"), std::string::npos);
}

}  // namespace
}  // namespace hx::security
