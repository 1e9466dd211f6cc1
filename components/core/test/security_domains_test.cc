// The domain ids a lab's governance and permissions name
// (hx/core/security_domains.h): what `hx security init --domains` reads,
// what it refuses (naming the option and the value), the <domains> element
// both documents carry, and a secure participant refused a domain its
// lab's directory does not name (hx::security::check_domain). Beside them,
// the GUID prefix an identity's certificate gives a participant
// (hx::security::guid_prefix), which decides who initiates a handshake.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hx/core/participant.h"
#include "hx/core/security.h"
#include "hx/core/security_domains.h"

namespace hx::security {
namespace {

std::vector<DomainRange> ranges(const std::string& text) { return parse_domains(text, "--domains").ranges; }

/// The message of the error parse_domains throws for `text` ("" when it takes it).
std::string refusal(const std::string& text) {
  try {
    parse_domains(text, "--domains");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SecurityDomains, TheDefaultIsEveryDomainThatOtherVendorsParse) {
  EXPECT_EQ(default_domains().ranges, (std::vector<DomainRange>{{0, 230}}));
  EXPECT_TRUE(portable(default_domains()));
  EXPECT_EQ(domains_xml(default_domains()), "<domains><id_range><min>0</min><max>230</max></id_range></domains>");
}

TEST(SecurityDomains, ReadsOneIdARangeAndAList) {
  EXPECT_EQ(ranges("7"), (std::vector<DomainRange>{{7, 7}}));
  EXPECT_EQ(ranges("0-230"), (std::vector<DomainRange>{{0, 230}}));
  EXPECT_EQ(ranges("7,42"), (std::vector<DomainRange>{{7, 7}, {42, 42}}));
  EXPECT_EQ(ranges(" 7 , 100-103 "), (std::vector<DomainRange>{{7, 7}, {100, 103}}));
  EXPECT_EQ(ranges("232"), (std::vector<DomainRange>{{232, 232}}));
}

TEST(SecurityDomains, TheTextReadsBackAsTheSameDomains) {
  for (const std::string text : {"7", "0-230", "7,42", "7,100-103,0"})
    EXPECT_EQ(domains_text(parse_domains(text, "--domains")), text);
  EXPECT_EQ(domains_text(single_domain(147)), "147");
}

TEST(SecurityDomains, TheXmlNamesAnIdAlonePlainlyAndARangeAsARange) {
  EXPECT_EQ(domains_xml(parse_domains("7,100-103", "--domains")),
            "<domains><id>7</id><id_range><min>100</min><max>103</max></id_range></domains>");
}

TEST(SecurityDomains, RefusesWhatIsNotADomainIdNamingTheOptionAndTheValue) {
  for (const std::string text : {"", "seven", "7,", "-3", "1-", "7.5", "233", "0-1000", "1234567"}) {
    const std::string message = refusal(text);
    EXPECT_NE(message.find("--domains: domains '" + text + "'"), std::string::npos) << text << ": " << message;
  }
  EXPECT_NE(refusal("233").find("domain id 233 is above 232"), std::string::npos) << refusal("233");
  EXPECT_NE(refusal("10-3").find("range '10-3' runs backwards"), std::string::npos) << refusal("10-3");
  EXPECT_NE(refusal("0-10,5").find("'5' overlaps 0-10"), std::string::npos) << refusal("0-10,5");
}

TEST(SecurityDomains, ContainsAndPortable) {
  const Domains d = parse_domains("7,100-103", "--domains");
  EXPECT_TRUE(contains(d, 7));
  EXPECT_TRUE(contains(d, 100));
  EXPECT_TRUE(contains(d, 103));
  EXPECT_FALSE(contains(d, 8));
  EXPECT_FALSE(contains(d, 104));
  EXPECT_TRUE(portable(parse_domains("230", "--domains")));
  EXPECT_FALSE(portable(parse_domains("231", "--domains")));
  EXPECT_FALSE(portable(parse_domains("0-232", "--domains")));
}

TEST(SecurityDomains, TheGovernanceAndThePermissionsNameTheLabsDomains) {
  const Domains lab = parse_domains("7,42", "--domains");
  EXPECT_NE(governance_xml(Protection::encrypt, lab).find("<domains><id>7</id><id>42</id></domains>"),
            std::string::npos);
  const Role* observer = find_role("observer");
  ASSERT_NE(observer, nullptr);
  const std::string permissions =
      permissions_xml("observer", "CN=observer,O=hx lab", *observer, "2026-01-01T00:00:00", "2027-01-01T00:00:00", lab);
  EXPECT_NE(permissions.find("<domains><id>7</id><id>42</id></domains>"), std::string::npos);
  // Without domains given, both name 0-230, never the 0-232 that Cyclone DDS 0.10 refuses.
  for (const std::string& xml : {governance_xml(), permissions_xml("observer", "CN=observer,O=hx lab", *observer,
                                                                   "2026-01-01T00:00:00", "2027-01-01T00:00:00")}) {
    EXPECT_NE(xml.find("<id_range><min>0</min><max>230</max></id_range>"), std::string::npos) << xml;
    EXPECT_EQ(xml.find("232"), std::string::npos) << xml;
  }
}

/// A directory with only DIR/domains holding `text` ("" : no such file).
std::string lab_with_domains(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hx_security_domains_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (!text.empty()) std::ofstream(dir / "domains") << text << "\n";
  return dir.string();
}

/// The message check_domain throws for `domain_id` in `dir` ("" when it lets it join).
std::string domain_refusal(const std::string& dir, int domain_id) {
  try {
    check_domain(files_for(dir, "observer"), domain_id);
  } catch (const DdsError& e) {
    return e.what();
  }
  return "";
}

TEST(SecurityDomains, AParticipantJoinsOnlyADomainOfItsLab) {
  const std::string lab = lab_with_domains("lab", "7,100-103");
  EXPECT_EQ(domain_refusal(lab, 7), "");
  EXPECT_EQ(domain_refusal(lab, 101), "");
  const std::string message = domain_refusal(lab, 8);
  EXPECT_NE(message.find(lab + "/domains: domain 8 is not among this lab's domains (7,100-103)"), std::string::npos)
      << message;
  EXPECT_NE(message.find("hx security init DIR --domain 8"), std::string::npos) << message;
  // A directory made before hx wrote DIR/domains: its documents name 0-232, nothing to check.
  EXPECT_EQ(domain_refusal(lab_with_domains("old", ""), 8), "");
  // A file that does not parse is named.
  const std::string broken = lab_with_domains("broken", "seven");
  EXPECT_NE(domain_refusal(broken, 7).find(broken + "/domains: domains 'seven'"), std::string::npos)
      << domain_refusal(broken, 7);
}

TEST(SecurityDomains, TheGuidPrefixIsTheOneFastDdsAnnouncesForTheCertificate) {
  // The observer of a lab made by hx security add (subject O=hx lab, CN=observer):
  // Fast DDS 2.9 announced participant a8197010:2eb0...:1c1 with it (seen in Cyclone's log).
  const char* observer_certificate =
    "-----BEGIN CERTIFICATE-----\n"
    "MIIBsDCCAVagAwIBAgIUbnFo7rSGnE+0H8IvT8K/7ZrELREwCgYIKoZIzj0EAwIw\n"
    "KjEPMA0GA1UECgwGaHggbGFiMRcwFQYDVQQDDA5oeCBpZGVudGl0eSBDQTAeFw0y\n"
    "NjEyMjIxMzM3MzlaFw0yNzEyMjIxMzM3MzlaMCQxDzANBgNVBAoMBmh4IGxhYjER\n"
    "MA8GA1UEAwwIb2JzZXJ2ZXIwWTATBgcqhkjOPQIBBggqhkjOPQMBBwNCAASpHHof\n"
    "z62locIgBmxxthDuNVh4QGg1TYlC9HI3rUAWrdu/kB0e7RcFDnSRMrhOGCUwoQnC\n"
    "l1EKAS173zExJotWo2AwXjAMBgNVHRMBAf8EAjAAMA4GA1UdDwEB/wQEAwIDiDAd\n"
    "BgNVHQ4EFgQU1do4EnWEM6yfyJDFshEcIubmI9owHwYDVR0jBBgwFoAURQdZn68V\n"
    "hV5MDTHMpUv0tAgFhwAwCgYIKoZIzj0EAwIDSAAwRQIhANvebGsFqfx7axZoqOdE\n"
    "ItXfC0uc3oRC9dW7e57x48h2AiAvnMKzRdtv+D7Dx9LWM7DQcLcw2ioivXjz3ZWU\n"
    "GW1qsw==\n"
    "-----END CERTIFICATE-----\n";
  const std::string file = lab_with_domains("guid", "") + "/cert.pem";
  std::ofstream(file) << observer_certificate;
  EXPECT_EQ(guid_prefix(file), "a81970102eb0");
  EXPECT_EQ(guid_prefix(file + ".missing"), "");
}

}  // namespace
}  // namespace hx::security
