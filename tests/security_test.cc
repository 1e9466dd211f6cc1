// DDS Security (issue 13) with real processes on the loopback profile:
// `hx security init/add` makes a lab's CAs and identities; the cable gateway
// and the tension solver run secure; then
//  - an authenticated observer reads hx/cable/state (the loop runs: commands
//    accepted) and is refused hx/cable/command, for reading and for writing;
//  - a participant without security, or with a certificate of another CA,
//    reads nothing, and its commands never reach the gateway;
//  - an expired certificate or a missing identity stops the process at once
//    with a message naming the file.
// DDS domains 140-143. Label `security`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "hx/cablePubSubTypes.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

std::string hx_command(const std::string& args) { return binary_dir() + "/hx " + args + " 2>&1"; }

/// The lab's security directories, made once: `lab` with the identities the
/// tests use, `other` a second lab (another CA) with an observer and a solver.
struct Labs {
  std::string root, lab, other;
};

const Labs& labs() {
  static const Labs l = [] {
    Labs x;
    x.root = scratch_dir("security");
    x.lab = x.root + "/lab";
    x.other = x.root + "/other";
    int code = -1;
    for (const std::string& args :
         {"security init " + x.lab, "security add " + x.lab + " cable_gateway --role cable_gateway",
          "security add " + x.lab + " tension_solver --role tension_solver",
          "security add " + x.lab + " observer --role observer", "security init " + x.other,
          "security add " + x.other + " observer --role observer",
          "security add " + x.other + " tension_solver --role tension_solver"}) {
      const std::string out = run_capture(hx_command(args), &code);
      EXPECT_EQ(code, 0) << "hx " << args << "\n" << out;
    }
    return x;
  }();
  return l;
}

/// commands_accepted of the newest of `samples` hx/cable/state samples read
/// with `security_args` ("" = no security); -1 when none was read.
long accepted_seen(int domain, const std::string& security_args, int samples = 3, double timeout_s = 8.0) {
  int code = -1;
  const std::string out = run_capture(hx_command("echo hx/cable/state -n " + std::to_string(samples) +
                                                 " --json --timeout " + std::to_string(timeout_s) + " --domain " +
                                                 std::to_string(domain) + " " + security_args),
                                      &code);
  const std::regex accepted("\"commands_accepted\":(\\d+)");
  long last = -1;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), accepted); it != std::sregex_iterator(); ++it)
    last = std::stol((*it)[1].str());
  if (code != 0) return -1;
  return last;
}

/// A participant in this process with `identity` of `dir` (none: no security).
struct Env {
  Env(const std::string& dir, const std::string& identity) {
    if (dir.empty()) {
      unsetenv("HX_SECURITY_DIR");
    } else {
      setenv("HX_SECURITY_DIR", dir.c_str(), 1);
      setenv("HX_SECURITY_IDENTITY", identity.c_str(), 1);
    }
  }
  ~Env() {
    unsetenv("HX_SECURITY_DIR");
    unsetenv("HX_SECURITY_IDENTITY");
  }
};

/// Writes 500 ordinary-looking commands at ~1 kHz on `domain`; false when
/// the writer could not even be created (refused by the permissions).
bool flood_commands(int domain, const std::string& dir, const std::string& identity) {
  Env env(dir, identity);
  try {
    Participant p(ParticipantOptions{domain, "", "hx_loopback", "intruder"});
    Writer<hx::CableCommandPubSubType> w(p, "hx/cable/command", "control_fast", "intruder");
    hx::CableCommand c;
    for (int i = 0; i < 8; ++i) c.tension_n()[i] = 20.0;
    c.mode(hx::CABLE_HYBRID);
    for (int k = 0; k < 500; ++k) {
      w.write(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  } catch (const DdsError& e) {
    std::printf("[security] %s/%s: %s\n", dir.empty() ? "(no security)" : dir.c_str(), identity.c_str(), e.what());
    return false;
  }
}

TEST(Security, TheSecureLoopRunsAndOnlyGrantedParticipantsTakePart) {
  const Labs& l = labs();
  const int domain = 140;
  const std::string dir = scratch_dir("security_loop");
  ChildProcess solver("hx_tension_solver", {"--security", l.lab, "--log-level", "warn"}, domain, dir + "/solver.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ChildProcess gateway("hx_cable_gateway",
                       {"--config", source_dir() + "/config/cable/gateway.yaml", "--security", l.lab, "--log-level",
                        "warn"},
                       domain, dir + "/gateway.log");

  // The authenticated observer reads the state: the loop runs secure.
  const long first = accepted_seen(domain, "--security " + l.lab, 3, 15.0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const long second = accepted_seen(domain, "--security " + l.lab);
  std::printf("[security] observer: commands_accepted %ld, 2 s later %ld\n", first, second);
  EXPECT_GT(first, 0) << "--- gateway\n" << read_file(dir + "/gateway.log") << "--- solver\n" << read_file(dir + "/solver.log");
  EXPECT_GT(second, first) << "the secure loop does not run";

  // It may not read the commands ...
  int code = -1;
  std::string out = run_capture(hx_command("echo hx/cable/command -n 1 --timeout 4 --domain " + std::to_string(domain) +
                                           " --security " + l.lab),
                                &code);
  EXPECT_NE(code, 0) << "the observer read hx/cable/command\n" << out;
  std::printf("[security] observer reading hx/cable/command: exit %d: %s", code, out.c_str());

  // ... nor write them: refused at creation, or never accepted.
  const bool created = flood_commands(domain, l.lab, "observer");
  std::printf("[security] observer's writer of hx/cable/command %s\n", created ? "created (samples must be dropped)"
                                                                               : "refused at creation");
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
  ASSERT_TRUE(solver.running()) << read_file(dir + "/solver.log");
}

TEST(Security, WithoutSecurityOrWithAnotherCaNothingIsReadAndNoCommandArrives) {
  const Labs& l = labs();
  const int domain = 141;
  const std::string dir = scratch_dir("security_outsiders");
  // The gateway alone: every command it accepts would be an outsider's.
  ChildProcess gateway("hx_cable_gateway",
                       {"--config", source_dir() + "/config/cable/gateway.yaml", "--security", l.lab, "--log-level",
                        "warn"},
                       domain, dir + "/gateway.log");
  EXPECT_EQ(accepted_seen(domain, "--security " + l.lab, 1, 15.0), 0) << read_file(dir + "/gateway.log");

  EXPECT_EQ(accepted_seen(domain, "", 1, 4.0), -1) << "a participant without security read hx/cable/state";
  EXPECT_EQ(accepted_seen(domain, "--security " + l.other, 1, 4.0), -1)
      << "a participant with another CA's certificate read hx/cable/state";

  EXPECT_TRUE(flood_commands(domain, "", ""));  // nothing refuses it locally: the gateway does
  // Another lab's solver: granted hx/cable/command by its own CA, so its
  // writer exists; it never authenticates with this lab.
  EXPECT_TRUE(flood_commands(domain, l.other, "tension_solver"));
  flood_commands(domain, l.lab, "observer");
  const long accepted = accepted_seen(domain, "--security " + l.lab);
  std::printf("[security] after 500 commands each from no security, another lab's solver and this lab's observer: commands_accepted %ld\n",
              accepted);
  EXPECT_EQ(accepted, 0);
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
}

TEST(Security, AnExpiredCertificateOrAMissingIdentityStopsTheProcessNamingTheFile) {
  const Labs& l = labs();
  // An identity whose certificate, from the lab's own CA, expired in 2020.
  const std::string expired = l.lab + "/identities/expired";
  std::filesystem::create_directories(expired);
  const std::string ca = l.root + "/expired_ca";
  std::filesystem::create_directories(ca);
  std::ofstream(ca + "/index.txt").close();
  std::ofstream(ca + "/serial") << "1000\n";
  std::ofstream(ca + "/ca.cnf") << "[ca]\ndefault_ca = d\n[d]\ndatabase = " << ca << "/index.txt\nnew_certs_dir = " << ca
                                << "\nserial = " << ca << "/serial\ndefault_md = sha256\npolicy = p\n[p]\n"
                                << "organizationName = supplied\ncommonName = supplied\n";
  int code = -1;
  std::string out = run_capture("openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " +
                                    expired + "/key.pem -out " + ca + "/req.csr -subj '/O=hx lab/CN=expired' 2>&1 && " +
                                    "openssl ca -batch -config " + ca + "/ca.cnf -cert " + l.lab + "/identity_ca.pem" +
                                    " -keyfile " + l.lab + "/identity_ca.key -in " + ca + "/req.csr -out " + expired +
                                    "/cert.pem -startdate 20200101000000Z -enddate 20200201000000Z -notext 2>&1",
                                &code);
  ASSERT_EQ(code, 0) << out;
  std::filesystem::copy_file(l.lab + "/identities/observer/permissions.p7s", expired + "/permissions.p7s",
                             std::filesystem::copy_options::overwrite_existing);

  out = run_capture(hx_command("echo hx/cable/state -n 1 --timeout 2 --domain 142 --security " + l.lab +
                               " --identity expired"),
                    &code);
  std::printf("[security] expired certificate: exit %d: %s", code, out.c_str());
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find(expired + "/cert.pem"), std::string::npos) << out;
  EXPECT_NE(out.find("expired on"), std::string::npos) << out;

  // A node without its identity does not start (and never runs unsecured).
  const std::string dir = scratch_dir("security_missing");
  ChildProcess gateway("hx_cable_gateway",
                       {"--config", source_dir() + "/config/cable/gateway.yaml", "--security", l.lab, "--identity",
                        "nobody", "--log-level", "warn"},
                       143, dir + "/gateway.log");
  EXPECT_NE(gateway.wait(std::chrono::seconds(10)), 0);
  const std::string log = read_file(dir + "/gateway.log");
  std::printf("[security] missing identity: %s", log.c_str());
  EXPECT_NE(log.find(l.lab + "/identities/nobody/cert.pem"), std::string::npos) << log;
  EXPECT_NE(log.find("hx security add"), std::string::npos) << log;
}

}  // namespace
}  // namespace hx::test
