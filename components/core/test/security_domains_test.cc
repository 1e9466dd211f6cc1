// The domain ids a lab's governance and permissions name
// (hx/core/security_domains.h): what `hx security init --domains` reads,
// what it refuses (naming the option and the value), and the <domains>
// element both documents carry.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace hx::security
