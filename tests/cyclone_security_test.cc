// Another vendor's secure client with an hx identity (docs/security.md,
// "Other vendors' secure clients"): Debian's Cyclone DDS 0.10
// (tests/cyclone/cyclone_secure_participant.cc) given the identity CA, a
// certificate and key, the permissions CA, governance.p7s and
// permissions.p7s that `hx security init|add` wrote.
//  - It parses both documents and creates its participant, for the default
//    domains (0-230), one domain (--domain) and a list (--domains). Before
//    hx named the lab's domains, Cyclone refused them ("Can not parse
//    governance file": its domain ids stop at 230).
//  - The handshake with an hx participant (Fast DDS 2.9) is recorded, not
//    asserted: it completes when Cyclone initiates it and fails when Fast
//    DDS does (the DH public key's encoding; docs/security.md). Which side
//    initiates follows the two certificates' subjects, so the test runs one
//    Cyclone identity of each kind and prints what happened.
// Loopback only: 127.0.0.1 unicast, no multicast. DDS domain 147. Label `security`.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hx/core/security.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

constexpr int kDomain = 147;

std::string hx_security(const std::string& args) {
  int code = -1;
  const std::string out = run_capture(binary_dir() + "/hx security " + args + " 2>&1", &code);
  EXPECT_EQ(code, 0) << "hx security " << args << "\n" << out;
  return out;
}

/// A Cyclone DDS configuration of `identity` in `lab`: its DDS Security
/// plugins (paths from the CycloneDDS package, HX_CYCLONE_SECURITY_*) on
/// the hx files, traffic on 127.0.0.1 only, warnings and errors to `log`.
std::string cyclone_config(const std::string& lab, const std::string& identity, const std::string& log) {
  const std::string own = lab + "/identities/" + identity;
  auto library = [](const char* path, const char* plugin) {
    return std::string("<Library path=\"") + path + "\" initFunction=\"init_" + plugin +
           "\" finalizeFunction=\"finalize_" + plugin + "\"/>";
  };
  const std::string file = own + "/cyclone.xml";
  std::ofstream(file)
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<CycloneDDS>\n  <Domain id=\"any\">\n"
      << "    <General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      << "<AllowMulticast>false</AllowMulticast></General>\n"
      << "    <Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>\n"
      << "    <Security>\n"
      << "      <Authentication>" << library(HX_CYCLONE_SECURITY_AUTH, "authentication")
      << "<IdentityCA>file:" << lab << "/identity_ca.pem</IdentityCA><IdentityCertificate>file:" << own
      << "/cert.pem</IdentityCertificate><PrivateKey>file:" << own << "/key.pem</PrivateKey></Authentication>\n"
      << "      <AccessControl>" << library(HX_CYCLONE_SECURITY_AC, "access_control")
      << "<PermissionsCA>file:" << lab << "/permissions_ca.pem</PermissionsCA><Governance>file:" << lab
      << "/governance.p7s</Governance><Permissions>file:" << own << "/permissions.p7s</Permissions></AccessControl>\n"
      << "      <Cryptographic>" << library(HX_CYCLONE_SECURITY_CRYPTO, "crypto") << "</Cryptographic>\n"
      << "    </Security>\n"
      << "    <Tracing><Verbosity>warning</Verbosity><OutputFile>" << log << "</OutputFile></Tracing>\n"
      << "  </Domain>\n</CycloneDDS>\n";
  return file;
}

struct CycloneRun {
  int exit_code = -1;
  std::string json;  // the participant's one line
  std::string log;   // Cyclone's warnings and errors (its log file, then its stderr)
};

/// The Cyclone participant of `identity` in `lab` on kDomain for `seconds`.
CycloneRun run_cyclone(const std::string& lab, const std::string& identity, double seconds) {
  const std::string log = lab + "/identities/" + identity + "/cyclone.log";
  std::remove(log.c_str());
  CycloneRun run;
  run.json = run_capture("CYCLONEDDS_URI=file://" + cyclone_config(lab, identity, log) + " " + binary_dir() +
                             "/hx_cyclone_secure_participant " + std::to_string(kDomain) + " " +
                             std::to_string(seconds) + " 2>" + log + ".stderr",
                         &run.exit_code);
  run.log = read_file(log) + read_file(log + ".stderr");
  return run;
}

TEST(CycloneSecurity, ACycloneClientParsesTheDocumentsOfAnHxIdentity) {
  const std::string root = scratch_dir("cyclone_security_parse");
  // The default domains, the lab's one domain, and a list: each as hx security init writes it.
  for (const std::string& domains : {std::string(), "--domain " + std::to_string(kDomain), std::string("--domains 7,140-147")}) {
    const std::string lab = root + "/lab" + std::to_string(domains.size());
    hx_security("init " + lab + " " + domains);
    hx_security("add " + lab + " cyclone_client --role observer");
    const CycloneRun run = run_cyclone(lab, "cyclone_client", 0.0);
    EXPECT_EQ(run.exit_code, 0) << domains << ": " << run.json << "\n" << run.log;
    EXPECT_NE(run.json.find("\"participant\":true"), std::string::npos) << domains << ": " << run.json;
    EXPECT_EQ(run.log.find("Can not parse"), std::string::npos) << domains << ":\n" << run.log;
    EXPECT_EQ(run.log.find("rror occurred while validating"), std::string::npos) << domains << ":\n" << run.log;
  }
}

/// What a Cyclone participant saw of the hx observer's reader, and why not.
std::string handshake_outcome(const CycloneRun& run) {
  if (run.json.find("hx/diagnostics/status") != std::string::npos)
    return "completed: Cyclone discovered the hx reader of hx/diagnostics/status through the encrypted discovery";
  const std::size_t failed = run.log.find("failed: ");
  const std::string reason = failed == std::string::npos ? "no error logged" : run.log.substr(failed, run.log.find(':', failed + 8) - failed);
  return "did not complete (" + reason + ")";
}

TEST(CycloneSecurity, TheHandshakeWithAnHxParticipantIsRecorded) {
  const std::string lab = scratch_dir("cyclone_security_handshake") + "/lab";
  hx_security("init " + lab);
  hx_security("add " + lab + " observer --role observer");
  // Cyclone identities until one's GUID is below the hx observer's (Cyclone
  // initiates) and one's above (Fast DDS initiates): fixed by the names.
  // (hx security guids lists them; the lower GUID initiates.)
  const std::string observer = security::guid_prefix(lab + "/identities/observer/cert.pem");
  ASSERT_FALSE(observer.empty());
  std::string cyclone_initiates, fastdds_initiates;
  for (int i = 0; i < 16 && (cyclone_initiates.empty() || fastdds_initiates.empty()); ++i) {
    const std::string name = "cyclone_client_" + std::to_string(i);
    hx_security("add " + lab + " " + name + " --role observer");
    const std::string prefix = security::guid_prefix(lab + "/identities/" + name + "/cert.pem");
    std::string& kind = prefix < observer ? cyclone_initiates : fastdds_initiates;
    if (kind.empty()) kind = name;
  }
  ASSERT_FALSE(cyclone_initiates.empty() || fastdds_initiates.empty());
  // The hx participant: an observer reading hx/diagnostics/status, secure, for the whole test.
  ChildProcess hx("hx", {"status", "--timeout", "20", "--security", lab}, kDomain, lab + "/hx_status.log");
  for (const auto& [identity, initiator] :
       std::vector<std::pair<std::string, std::string>>{{cyclone_initiates, "Cyclone"}, {fastdds_initiates, "Fast DDS"}}) {
    const CycloneRun run = run_cyclone(lab, identity, 6.0);
    // What is asserted: both sides parse each other's documents and create their participants.
    EXPECT_EQ(run.exit_code, 0) << identity << ": " << run.json << "\n" << run.log;
    EXPECT_EQ(run.log.find("Can not parse"), std::string::npos) << identity << ":\n" << run.log;
    const std::string outcome = handshake_outcome(run);
    std::printf("[cyclone_security_test] handshake initiated by %s (Cyclone identity %s, hx identity observer): %s\n",
                initiator.c_str(), identity.c_str(), outcome.c_str());
    RecordProperty("handshake_initiated_by_" + std::string(initiator == "Cyclone" ? "cyclone" : "fastdds"), outcome);
  }
  EXPECT_TRUE(hx.running()) << "the hx observer stopped:\n" << read_file(lab + "/hx_status.log");
}

}  // namespace
}  // namespace hx::test
