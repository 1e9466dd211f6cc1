// How a process's domain options are read (hx/core/domain.h): $HX_DOMAIN is
// the default of --domain, the command line wins, an empty variable counts
// as unset; and participant_options carries them, the name and the role.
#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "hx/core/domain.h"

namespace hx {
namespace {

/// Parses `args` (after the program name) with HX_DOMAIN set to `env` (nullptr: unset).
DomainOptions parse(const char* env, std::vector<std::string> args) {
  if (env) setenv("HX_DOMAIN", env, 1);
  else unsetenv("HX_DOMAIN");
  CLI::App app{"domain_test"};
  DomainOptions options;
  add_domain_options(app, options, "observer");
  args.insert(args.begin(), "domain_test");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  unsetenv("HX_DOMAIN");
  return options;
}

TEST(DomainOptions, DefaultsToDomainZeroAndTheDefaultFiles) {
  const DomainOptions d = parse(nullptr, {});
  EXPECT_EQ(d.domain_id, 0);
  EXPECT_EQ(d.profiles_file, "");
  EXPECT_EQ(d.participant_profile, "");
}

TEST(DomainOptions, TheEnvironmentSetsTheDefaultAndTheCommandLineWins) {
  EXPECT_EQ(parse("17", {}).domain_id, 17);
  EXPECT_EQ(parse("17", {"--domain", "4"}).domain_id, 4);
  EXPECT_EQ(parse("", {}).domain_id, 0);
}

TEST(DomainOptions, ProfilesFileAndProfileComeFromTheirOptions) {
  const DomainOptions d = parse(nullptr, {"--dds-profiles", "/lab/ws.xml", "--dds-participant", "hx_lab"});
  EXPECT_EQ(d.profiles_file, "/lab/ws.xml");
  EXPECT_EQ(d.participant_profile, "hx_lab");
}

TEST(DomainOptions, ADomainOutOfRangeIsRefused) {
  EXPECT_THROW(parse(nullptr, {"--domain", "233"}), CLI::ValidationError);
}

TEST(ParticipantOptionsOf, CarryTheDomainTheNameAndTheRole) {
  DomainOptions d;
  d.domain_id = 7;
  d.profiles_file = "/lab/profiles.xml";
  d.participant_profile = "hx_lab";
  const ParticipantOptions node = participant_options(d, "tension_solver", ParticipantRole::kNode);
  EXPECT_EQ(node.domain_id, 7);
  EXPECT_EQ(node.profiles_file, "/lab/profiles.xml");
  EXPECT_EQ(node.participant_profile, "hx_lab");
  EXPECT_EQ(node.name, "tension_solver");
  EXPECT_FALSE(node.observer);
  EXPECT_TRUE(participant_options(d, "recorder_rx", ParticipantRole::kObserver).observer);
}

}  // namespace
}  // namespace hx
