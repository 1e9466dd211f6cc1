#include "hx/core/security.h"
#include "hx/core/topic_registry.h"

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <fnmatch.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "hx/core/participant.h"

namespace hx::security {

Files files_for(const std::string& dir, const std::string& identity) {
  Files f;
  f.dir = dir;
  f.identity = identity;
  f.identity_ca = dir + "/identity_ca.pem";
  f.permissions_ca = dir + "/permissions_ca.pem";
  f.governance = dir + "/governance.p7s";
  f.domains = dir + "/domains";
  const std::string own = dir + "/identities/" + identity;
  f.certificate = own + "/cert.pem";
  f.private_key = own + "/key.pem";
  f.permissions = own + "/permissions.p7s";
  return f;
}

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Certificate = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;

[[noreturn]] void fail(const Files& f, const std::string& file, const std::string& reason) {
  throw DdsError("security: " + file + ": " + reason + " (identity '" + f.identity + "' in " + f.dir +
                 "; docs/security.md)");
}

void expect_readable(const Files& f, const std::string& file, const std::string& made_by) {
  std::ifstream in(file);
  if (!in) fail(f, file, "missing or unreadable (made by " + made_by + ")");
}

Certificate read_certificate(const Files& f, const std::string& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(f, file, "cannot be opened");
  Certificate cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(f, file, "not a PEM certificate");
  return cert;
}

std::string time_text(const ASN1_TIME* t) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

}  // namespace

void check(const Files& f) {
  const std::string init = "hx security init " + f.dir;
  const std::string add = "hx security add " + f.dir + " " + f.identity + " --role ROLE";
  expect_readable(f, f.identity_ca, init);
  expect_readable(f, f.permissions_ca, init);
  expect_readable(f, f.governance, init);
  expect_readable(f, f.certificate, add);
  expect_readable(f, f.private_key, add);
  expect_readable(f, f.permissions, add);
  const Certificate ca = read_certificate(f, f.identity_ca);
  const Certificate cert = read_certificate(f, f.certificate);
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) < 0)
    fail(f, f.certificate, "expired on " + time_text(X509_get0_notAfter(cert.get())) + " (issue a new one: " + add + ")");
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) > 0)
    fail(f, f.certificate, "not valid before " + time_text(X509_get0_notBefore(cert.get())));
  if (X509_cmp_current_time(X509_get0_notAfter(ca.get())) < 0)
    fail(f, f.identity_ca, "the identity CA expired on " + time_text(X509_get0_notAfter(ca.get())));
  EVP_PKEY* ca_key = X509_get0_pubkey(ca.get());
  if (!ca_key || X509_verify(cert.get(), ca_key) != 1)
    fail(f, f.certificate, "not issued by this lab's identity CA " + f.identity_ca);
  Bio key_bio(BIO_new_file(f.private_key.c_str(), "r"));
  Key key(key_bio ? PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) fail(f, f.private_key, "not a PEM private key (or it is encrypted)");
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    fail(f, f.private_key, "does not match the certificate " + f.certificate);
}

Domains read_domains(const std::string& dir) {
  const std::string file = dir + "/domains";
  std::ifstream in(file);
  if (!in) return Domains{};
  std::string text;
  std::getline(in, text);
  return parse_domains(text, file);
}

void check_domain(const Files& f, int domain_id) {
  Domains domains;
  try {
    domains = read_domains(f.dir);
  } catch (const std::invalid_argument& e) {  // it names the file
    throw DdsError("security: " + std::string(e.what()) + " (identity '" + f.identity + "' in " + f.dir +
                   "; docs/security.md)");
  }
  if (domains.ranges.empty() || contains(domains, domain_id)) return;
  fail(f, f.domains,
       "domain " + std::to_string(domain_id) + " is not among this lab's domains (" + domains_text(domains) +
           "): its governance and permissions let nobody join it; run on one of them, or make a directory for it: "
           "hx security init DIR --domain " + std::to_string(domain_id));
}

std::string guid_prefix(const std::string& certificate_file) {
  Bio bio(BIO_new_file(certificate_file.c_str(), "r"));
  Certificate cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) return "";
  unsigned char* der = nullptr;
  const int length = i2d_X509_NAME(X509_get_subject_name(cert.get()), &der);
  if (length <= 0) return "";
  unsigned char hash[EVP_MAX_MD_SIZE];
  unsigned int hash_length = 0;
  const int digested = EVP_Digest(der, static_cast<std::size_t>(length), hash, &hash_length, EVP_sha256(), nullptr);
  OPENSSL_free(der);
  if (digested != 1) return "";
  uint64_t first_48_bits = 0;
  for (int i = 0; i < 6; ++i) first_48_bits = (first_48_bits << 8) | hash[i];
  char text[24];
  std::snprintf(text, sizeof text, "%012llx",
                static_cast<unsigned long long>((first_48_bits >> 1) | (uint64_t{1} << 47)));
  return text;
}

void apply(const Files& f, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string identity_for(const std::string& name, bool observer) {
  if (const char* id = std::getenv("HX_SECURITY_IDENTITY"); id && *id) return id;
  return observer ? "observer" : name;
}

namespace {
// Whether one of `grants` covers `topic`; a registry pattern
// (hx/glove/{glove}/state) is covered when every instance of it is.
bool granted_by(const std::vector<std::string>& grants, const std::string& topic) {
  const std::string name = is_topic_pattern(topic) ? topic_for(topic, DeviceNames{"*", "*"}) : topic;
  for (const std::string& pattern : grants)
    if (fnmatch(pattern.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}
}  // namespace

bool may_publish(const Role& role, const std::string& topic) { return granted_by(role.publishes, topic); }

bool may_subscribe(const Role& role, const std::string& topic) { return granted_by(role.subscribes, topic); }

Role for_devices(const Role& role, const std::string& glove, const std::string& platform) {
  const DeviceNames every{"*", "*"};
  const DeviceNames these{glove.empty() ? "*" : glove, platform.empty() ? "*" : platform};
  const auto restrict = [&](std::vector<std::string>& grants) {
    for (std::string& g : grants)
      for (const TopicInfo& t : topic_registry())
        if (is_topic_pattern(t.name) && g == topic_for(t.name, every)) g = topic_for(t.name, these);
  };
  Role out = role;
  restrict(out.publishes);
  restrict(out.subscribes);
  return out;
}

std::optional<Role> issued_role(const std::string& dir, const std::string& identity) {
  std::ifstream in(dir + "/identities/" + identity + "/role");
  std::string name, line, glove, platform;
  std::getline(in, name);
  while (std::getline(in, line)) {
    if (line.rfind("glove=", 0) == 0) glove = line.substr(6);
    if (line.rfind("platform=", 0) == 0) platform = line.substr(9);
  }
  const Role* role = find_role(name);
  if (!role) return std::nullopt;
  return for_devices(*role, glove, platform);
}

std::string refusal(const std::string& identity, const std::vector<std::string>& topics, bool publish) {
  const char* dir = std::getenv("HX_SECURITY_DIR");
  if (!dir || !*dir) return "";
  const std::string role_name = role_of(dir, identity);
  const std::optional<Role> issued = issued_role(dir, identity);
  const Role* role = issued ? &*issued : nullptr;
  std::string refused;
  for (const std::string& topic : topics) {
    const bool granted = role && (publish ? may_publish(*role, topic) : may_subscribe(*role, topic));
    if (!granted && (" " + refused + ",").find(" " + topic + ",") == std::string::npos)
      refused += (refused.empty() ? "" : ", ") + topic;
  }
  if (refused.empty()) return "";
  return "identity '" + identity + "' in " + dir + " (" +
         (role ? "role " + role_name : role_name.empty() ? std::string("no role file") : "unknown role " + role_name) +
         ") may not " + (publish ? "publish " : "read ") + refused + " (hx security roles; docs/security.md)";
}

std::string role_of(const std::string& dir, const std::string& identity) {
  std::ifstream in(dir + "/identities/" + identity + "/role");
  std::string role;
  std::getline(in, role);
  return role;
}

Protection parse_protection(const std::string& text) {
  if (text == "encrypt") return Protection::encrypt;
  if (text == "payload") return Protection::payload;
  if (text == "sign") return Protection::sign;
  throw std::invalid_argument("unknown protection '" + text + "' (expected encrypt, payload or sign)");
}

std::string governance_xml(Protection protection, const Domains& domains) {
  // One rule for every domain of the lab. Nobody unauthenticated joins; discovery
  // and liveliness are encrypted (who is in the lab and what it offers is
  // not for the network). Device and control topics: payload encrypted and
  // submessages signed, so a command is neither read nor forged nor
  // replayed out of order. Diagnostics: signed, not secret.
  auto rule = [](const char* expression, const char* metadata, const char* data) {
    return std::string("        <topic_rule>\n          <topic_expression>") + expression +
           "</topic_expression>\n"
           "          <enable_discovery_protection>true</enable_discovery_protection>\n"
           "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
           "          <enable_read_access_control>true</enable_read_access_control>\n"
           "          <enable_write_access_control>true</enable_write_access_control>\n"
           "          <metadata_protection_kind>" + metadata + "</metadata_protection_kind>\n"
           "          <data_protection_kind>" + data + "</data_protection_kind>\n"
           "        </topic_rule>\n";
  };
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
             "  <domain_access_rules>\n"
             "    <domain_rule>\n"
             "      ") + domains_xml(domains) + "\n" +
         std::string(
             "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
             "      <enable_join_access_control>true</enable_join_access_control>\n"
             "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
             "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
             "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
             "      <topic_access_rules>\n") +
         rule("hx/diagnostics/*", "NONE", "SIGN") +
         rule("*", protection == Protection::payload ? "NONE" : "SIGN", protection == Protection::sign ? "SIGN" : "ENCRYPT") +
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& grant_name, const std::string& subject, const Role& role,
                            const std::string& not_before, const std::string& not_after, const Domains& domains) {
  auto topics = [](const char* kind, const std::vector<std::string>& names) {
    if (names.empty()) return std::string();
    std::string out = std::string("        <") + kind + ">\n          <topics>\n";
    for (const std::string& n : names) out += "            <topic>" + n + "</topic>\n";
    return out + "          </topics>\n        </" + kind + ">\n";
  };
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" + grant_name + "\">\n"
         "      <subject_name>" + subject + "</subject_name>\n"
         "      <validity><not_before>" + not_before + "</not_before><not_after>" + not_after +
         "</not_after></validity>\n"
         "      <allow_rule>\n"
         "        " + domains_xml(domains) + "\n" +
         topics("publish", role.publishes) + topics("subscribe", role.subscribes) +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace hx::security
