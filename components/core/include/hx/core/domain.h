// How every hx process joins the DDS domain: the nodes (NodeRuntime), the
// observers (the recorder, the bridge: hx/core/observer.h) and the hx tools.
// The options come from one place, the command line over the environment,
// and one function turns them into a participant's options.
//
//   hx::DomainOptions domain;
//   hx::add_domain_options(app, domain, "observer");   // before parsing
//   hx::Participant p(hx::participant_options(domain, "hx_echo", hx::ParticipantRole::kObserver));
//
// The environment: $HX_DOMAIN (hx launch passes its --domain to every node
// this way) is the default of --domain; $HX_DDS_PROFILES the default of
// --dds-profiles (default_profiles_file()); $HX_SECURITY_DIR and
// $HX_SECURITY_IDENTITY, set by --security / --identity, make every
// participant of the process secure (hx/core/security.h).
#pragma once

namespace CLI {
class App;  // <CLI/CLI.hpp>: only the .cc files that add options include it
}  // namespace CLI

#include <string>

#include "hx/core/participant.h"

namespace hx {

struct DomainOptions {
  int domain_id = 0;                // --domain; default $HX_DOMAIN, else 0
  std::string profiles_file;        // --dds-profiles; empty: default_profiles_file()
  std::string participant_profile;  // --dds-participant; empty: choose_participant_profile()
};

/// --domain, --dds-profiles, --dds-participant, --security and --identity.
/// Call before parsing: $HX_DOMAIN becomes the default of --domain.
/// `default_identity` says in --help whose identity a secure participant
/// uses when --identity is not given.
void add_domain_options(CLI::App& app, DomainOptions& options, const std::string& default_identity);

/// What a participant is for. An observer (a tool, the recorder, the bridge)
/// watches every topic: it takes hx_lab_observer when the profiles file has
/// it (a discovery server's SUPER_CLIENT) and, secure, the identity
/// "observer" unless one is given.
enum class ParticipantRole { kNode, kObserver };

/// The options of the participant `name` of this process on `domain`: the
/// one place where a process's domain options become a participant's.
ParticipantOptions participant_options(const DomainOptions& domain, const std::string& name, ParticipantRole role);

}  // namespace hx
