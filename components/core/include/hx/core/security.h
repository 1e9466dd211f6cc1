// DDS Security for hx (docs/security.md): the roles that grant topics, the
// layout of a security directory, the check of an identity's files and the
// participant properties that turn the builtin plugins on.
//
//   DIR/identity_ca.pem  permissions_ca.pem  governance.p7s  domains   (hx security init DIR [--domains D])
//   DIR/identities/NAME/cert.pem key.pem permissions.p7s role     (hx security add DIR NAME --role ROLE)
//
// A participant is secure when $HX_SECURITY_DIR is set (nodes: --security;
// tools: --security); its identity is $HX_SECURITY_IDENTITY (--identity),
// else a node's name, else "observer" for the tools.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace CLI {
class App;  // <CLI/CLI.hpp>: only the .cc files that add options include it
}  // namespace CLI

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hx/core/security_domains.h"

namespace hx::security {

/// What one role may publish and subscribe (topic names or fnmatch patterns).
struct Role {
  std::string name;
  std::string description;
  std::vector<std::string> publishes;
  std::vector<std::string> subscribes;
};

/// Every role, defined once beside the topic registry (topics.cc).
const std::vector<Role>& roles();
/// nullptr when unknown.
const Role* find_role(std::string_view name);
/// The roles of the hx tools (recorder, bridge, replay, operator, probe,
/// observer), which read and write by topic name; every other role is a
/// component's, whose grants are its hx::Component ports (tests/ports_test.cc).
bool is_tool_role(std::string_view name);
/// Whether `role` grants publishing `topic` (its names are fnmatch patterns).
bool may_publish(const Role& role, const std::string& topic);
/// Whether `role` grants reading `topic`.
bool may_subscribe(const Role& role, const std::string& topic);
/// In a secure process ($HX_SECURITY_DIR set): which of `topics` `identity`
/// may not read (or, with `publish`, write), naming its role and the
/// directory; "" when it may use them all, or without security. From the
/// role file that `hx security add` wrote beside the signed permissions.
std::string refusal(const std::string& identity, const std::vector<std::string>& topics, bool publish);
/// The role `hx security add` gave `identity` in `dir` (DIR/identities/NAME/role);
/// empty when the file is missing.
std::string role_of(const std::string& dir, const std::string& identity);

/// The files of one identity in a security directory.
struct Files {
  std::string dir, identity;
  std::string identity_ca, permissions_ca, governance;  // shared by the lab
  std::string domains;                                  // the lab's domain ids (read_domains)
  std::string certificate, private_key, permissions;    // the identity's
};
Files files_for(const std::string& dir, const std::string& identity);

/// Checks that every file exists and is readable, that the certificate is
/// valid now, issued by the lab's identity CA and matches the private key.
/// Throws hx::DdsError naming the file and the reason.
void check(const Files& files);

/// The domain ids that `hx security init` wrote to DIR/domains, which its
/// governance names and `hx security add` writes into every permissions
/// document. Empty ranges when the file is missing (a directory made before
/// hx wrote it: its documents name 0-232). Throws std::invalid_argument
/// naming the file when it does not parse.
Domains read_domains(const std::string& dir);

/// A secure participant on `domain_id` needs a directory whose documents
/// name it: throws hx::DdsError naming the directory, its domains and how
/// to make one that has it. Nothing to check when DIR/domains is missing.
void check_domain(const Files& files, int domain_id);

/// The first 6 bytes of the GUID prefix that a secure participant with
/// `certificate_file` takes, as 12 hex digits ("" when it cannot be read):
/// the SHA-256 of the certificate's DER subject, shifted right one bit, the
/// top bit set (DDS Security 1.1, 9.3.3). Fixed by the subject, so by the
/// identity's name. Of two participants, the one with the lower GUID
/// initiates the authentication handshake (Fast DDS 2.9 and Cyclone DDS 0.10
/// alike), which decides whether another vendor's client authenticates
/// (docs/security.md, "Other vendors' secure clients").
std::string guid_prefix(const std::string& certificate_file);

/// The DDS Security properties (PKI-DH, Access-Permissions, AES-GCM-GMAC).
void apply(const Files& files, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// The identity a participant uses: $HX_SECURITY_IDENTITY, else `name`, or
/// "observer" for a tool (observer participants).
std::string identity_for(const std::string& name, bool observer);

/// --security DIR and --identity NAME: set $HX_SECURITY_DIR and
/// $HX_SECURITY_IDENTITY for every participant of the process.
/// `default_identity` says what the identity is when none is given.
void add_security_options(CLI::App& app, const std::string& default_identity);  // in domain.cc

/// How the governance protects the hx topics other than diagnostics (which
/// are signed either way; docs/security.md, "Protection"):
///  - encrypt (the default of `hx security init`): payload encrypted and
///    every submessage signed, so a recorded sample cannot be replayed with a
///    new sequence number;
///  - payload (`--protection payload`): payload encrypted (AES-GCM, which
///    also authenticates it), submessages unsigned; about half the cost per
///    hop, without that replay protection;
///  - sign (`--protection sign`): payload and submessages signed, readable
///    on the wire (to measure what encryption itself costs).
enum class Protection { encrypt, payload, sign };
/// "encrypt", "payload" or "sign"; throws std::invalid_argument otherwise.
Protection parse_protection(const std::string& text);

/// `role` for the devices named (an empty name: every instance of that
/// kind): each grant of a device's topics (hx/cable/*/command) names that
/// device (hx/cable/b/command), so that platform a's solver cannot command b.
Role for_devices(const Role& role, const std::string& glove, const std::string& platform);
/// The role an identity of `dir` was issued (hx security add: its role
/// file, with the devices it names), nullopt without a role file or for an
/// unknown role.
std::optional<Role> issued_role(const std::string& dir, const std::string& identity);

/// The governance document (unsigned): who may join `domains`, what is protected how.
std::string governance_xml(Protection protection = Protection::encrypt, const Domains& domains = default_domains());
/// The permissions document (unsigned) of `subject` (RFC 2253) with `role`
/// on `domains`, valid between the two times (ISO 8601, UTC, "2026-12-16T00:00:00").
std::string permissions_xml(const std::string& grant_name, const std::string& subject, const Role& role,
                            const std::string& not_before, const std::string& not_after,
                            const Domains& domains = default_domains());

}  // namespace hx::security
