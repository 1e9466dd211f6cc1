// The grants of DDS Security (hx::security::roles(), docs/security.md):
// who may write the devices' commands and states, and the documents that
// `hx security init|add` sign.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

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
  EXPECT_EQ(publishers_of("hx/cable/a/command", true), std::set<std::string>{"tension_solver"});
  EXPECT_EQ(publishers_of("hx/glove/right/command", true), std::set<std::string>{"lookup_service"});
}

TEST(SecurityRoles, OnlyTheGatewaysPublishTheDeviceStatesBesidesAReplay) {
  EXPECT_EQ(publishers_of("hx/cable/a/state", false), std::set<std::string>{"cable_gateway"});
  EXPECT_EQ(publishers_of("hx/glove/right/state", false), std::set<std::string>{"dexmo_gateway"});
}

TEST(SecurityRoles, EveryComponentPublishesItsStatusAndTheObserverWritesNothing) {
  for (const Role& r : roles()) {
    if (r.name == "observer" || r.name == "replay" || r.name == "operator") continue;  // tools, not components
    EXPECT_TRUE(may_publish(r, std::string(topics::kStatus.name))) << r.name;
  }
  const Role* observer = find_role("observer");
  ASSERT_NE(observer, nullptr);
  EXPECT_TRUE(observer->publishes.empty());
  for (const char* secret : {"hx/cable/a/command", "hx/glove/right/command"})
    EXPECT_EQ(std::count(observer->subscribes.begin(), observer->subscribes.end(), secret), 0) << secret;
}

TEST(SecurityRoles, ReplayMayPublishEveryRegisteredTopicButTheCommands) {
  const Role* replay = find_role("replay");
  ASSERT_NE(replay, nullptr);
  for (const TopicInfo& t : topic_registry()) {
    const std::string name(t.name);
    const bool command = name == "hx/cable/{platform}/command" || name == "hx/glove/{glove}/command";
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

/// The component roles a registry entry's `writers` names: "scene_service /
/// demo_environment", "cable_gateway (sim)", "every component"; the tools'
/// own words ("hx replay", "a viewer") name none.
std::set<std::string> component_writers_named(const TopicInfo& topic, const std::set<std::string>& components) {
  const std::string writers(topic.writers);
  if (writers == "every component") return components;
  std::set<std::string> named;
  std::size_t start = 0;
  while (start <= writers.size()) {
    const std::size_t slash = std::min(writers.find(" / ", start), writers.size());
    std::string item = writers.substr(start, slash - start);
    item = item.substr(0, item.find(" ("));  // "cable_gateway (sim)"
    if (components.count(item)) named.insert(item);
    start = slash + 3;
  }
  return named;
}

TEST(SecurityRoles, TheRegistrysWritersAreTheComponentRolesGrantedToPublish) {
  std::set<std::string> components;
  for (const Role& r : roles())
    if (!is_tool_role(r.name)) components.insert(r.name);
  ASSERT_EQ(components.count("tension_solver"), 1u);
  for (const TopicInfo& t : topic_registry()) {
    std::set<std::string> granted;
    for (const std::string& c : components) {
      const std::vector<std::string>& p = find_role(c)->publishes;
      // A device's topic is granted for every instance (hx/glove/*/state).
      if (std::find(p.begin(), p.end(), topic_for(t.name, DeviceNames{"*", "*"})) != p.end()) granted.insert(c);
    }
    EXPECT_EQ(component_writers_named(t, components), granted) << t.name << ": writers '" << t.writers << "'";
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
  EXPECT_EQ(xml.find("<topic>hx/glove/right/command</topic>"), std::string::npos);
}

}  // namespace
}  // namespace hx::security
