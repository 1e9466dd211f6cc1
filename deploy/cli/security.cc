// hx security: the certificates and signed documents of a secure lab.
//   hx security init DIR [--domain N | --domains D] [--days N]   two CAs + the signed governance of domains D (0-230)
//   hx security add DIR NAME --role ROLE [--glove G] [--platform P] [--days N]
//                                                       an identity and its signed permissions (of one device)
//   hx security guids DIR                               every identity's GUID prefix, lowest first
//   hx security roles                                   what each role may publish and read
// Uses the openssl program (Debian: openssl). See docs/security.md.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>

#include "cli.h"
#include "hx/core/security.h"
#include "hx/core/topic_registry.h"

namespace hx::cli {

namespace {

namespace fs = std::filesystem;

struct SecurityOptions {
  std::string dir, name, role;
  std::string glove, platform;  // the devices its grants name (empty: every instance)
  int days = 0;
  bool replace = false;
  std::string protection = "encrypt";
  int domain = -1;      // init --domain: the lab's one domain; -1: not given
  std::string domains;  // init --domains: "0-230", "7,42"; empty: not given
};

/// The domains `hx security init` writes: --domain, else --domains, else 0-230.
security::Domains init_domains(const SecurityOptions& o) {
  if (o.domain >= 0) return security::single_domain(o.domain);
  if (!o.domains.empty()) {
    try {
      return security::parse_domains(o.domains, "--domains");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  return security::default_domains();
}

/// The domains of an existing directory for `hx security add`: DIR/domains,
/// or 0-232, what its governance names, for a directory made before hx wrote that file.
security::Domains lab_domains(const std::string& dir) {
  security::Domains domains;
  try {
    domains = security::read_domains(dir);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("hx security: " + std::string(e.what()));
  }
  if (!domains.ranges.empty()) return domains;
  std::cerr << "hx security: " << dir << "/domains is missing (made before hx wrote it; its governance names "
            << "domains 0-232, which other vendors' DDS refuse): the permissions name the same; for other vendors' "
            << "clients make a new directory (docs/security.md, \"Domains\")\n";
  return security::Domains{{security::DomainRange{0, security::kMaxDomainId}}};
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `openssl args...`; returns its stdout. Throws with its stderr when it fails.
std::string openssl(const std::vector<std::string>& args, const std::string& scratch) {
  const std::string out_file = scratch + "/.openssl.out", err_file = scratch + "/.openssl.err";
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::fopen(out_file.c_str(), "w");
    FILE* err = std::fopen(err_file.c_str(), "w");
    if (out) dup2(fileno(out), 1);
    if (err) dup2(fileno(err), 2);
    std::vector<char*> argv;
    std::vector<std::string> all = {"openssl"};
    all.insert(all.end(), args.begin(), args.end());
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp("openssl", argv.data());
    std::fprintf(stderr, "cannot run openssl: %s (Debian package: openssl)\n", std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string out = read_all(out_file), err = read_all(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command = "openssl";
    for (const std::string& a : args) command += " " + a;
    throw std::runtime_error("hx security: `" + command + "` failed:\n" + err);
  }
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("hx security: cannot write " + path + ": " + std::strerror(errno));
}

/// UTC, ISO 8601 without zone ("2026-12-16T17:00:00"), `offset_s` from now.
std::string iso_time(int64_t offset_s) {
  const std::time_t t = std::time(nullptr) + offset_s;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

/// A CA: EC P-256 key and a self-signed certificate whose keyUsage has
/// digitalSignature (Fast DDS 2.9 refuses signed documents otherwise).
void make_ca(const std::string& dir, const std::string& base, const std::string& common_name, int days) {
  openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
           dir + "/" + base + ".key", "-out", dir + "/" + base + ".pem", "-days", std::to_string(days), "-subj",
           "/O=hx lab/CN=" + common_name, "-addext", "basicConstraints=critical,CA:TRUE", "-addext",
           "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"},
          dir);
  chmod((dir + "/" + base + ".key").c_str(), 0600);
}

/// Signs `xml` with the permissions CA into `p7s` (S/MIME, clear text).
void sign(const std::string& dir, const std::string& xml, const std::string& p7s) {
  openssl({"smime", "-sign", "-text", "-in", xml, "-out", p7s, "-signer", dir + "/permissions_ca.pem", "-inkey",
           dir + "/permissions_ca.key"},
          dir);
}

int run_init(const SecurityOptions& o) {
  const security::Domains domains = init_domains(o);
  if (fs::exists(o.dir + "/identity_ca.pem"))
    throw std::runtime_error("hx security: " + o.dir + " is already a security directory (identity_ca.pem exists); "
                             "its CAs sign every identity of the lab: make a new one elsewhere to start over");
  fs::create_directories(o.dir + "/identities");
  chmod(o.dir.c_str(), 0700);
  std::cerr << "hx security: identity CA (signs every participant's certificate)\n";
  make_ca(o.dir, "identity_ca", "hx identity CA", o.days);
  std::cerr << "hx security: permissions CA (signs the governance and every permissions document)\n";
  make_ca(o.dir, "permissions_ca", "hx permissions CA", o.days);
  write_file(o.dir + "/governance.xml",
             security::governance_xml(security::parse_protection(o.protection), domains));
  sign(o.dir, o.dir + "/governance.xml", o.dir + "/governance.p7s");
  write_file(o.dir + "/domains", security::domains_text(domains) + "\n");
  std::cerr << "hx security: wrote " << o.dir << "/{identity_ca,permissions_ca}.{pem,key}, governance.xml and its "
            << "signed governance.p7s (domains " << security::domains_text(domains) << ", protection " << o.protection
            << ", valid " << o.days << " days). Keep the two .key files off the lab's machines; "
            << "next: hx security add " << o.dir << " NAME --role ROLE\n";
  if (!security::portable(domains))
    std::cerr << "hx security: note: domain ids above " << security::kMaxPortableDomainId
              << ": Fast DDS takes them, other vendors' DDS (Cyclone DDS 0.10) refuse the governance and every "
              << "permissions document (docs/security.md, \"Domains\")\n";
  return 0;
}

int run_add(const SecurityOptions& o) {
  const security::Role* role = security::find_role(o.role);
  if (!role) {
    std::string known;
    for (const security::Role& r : security::roles()) known += (known.empty() ? "" : ", ") + r.name;
    throw std::runtime_error("hx security: unknown role '" + o.role + "' (known: " + known + ")");
  }
  if (!std::regex_match(o.name, std::regex("[A-Za-z0-9_.-]+")))
    throw std::runtime_error("hx security: identity name '" + o.name + "': letters, digits, '_', '.' and '-' only");
  for (const char* f : {"identity_ca.pem", "identity_ca.key", "permissions_ca.pem", "permissions_ca.key"})
    if (!fs::exists(o.dir + "/" + f))
      throw std::runtime_error("hx security: " + o.dir + "/" + f + " is missing: run hx security init " + o.dir +
                               " first (the CA keys are needed to add an identity)");
  const security::Domains domains = lab_domains(o.dir);
  const std::string own = o.dir + "/identities/" + o.name;
  if (fs::exists(own + "/cert.pem") && !o.replace)
    throw std::runtime_error("hx security: identity '" + o.name + "' exists (" + own +
                             "); --replace issues a new key and certificate (rotation)");
  fs::create_directories(own);
  const std::string ext = own + "/.ext.cnf";
  write_file(ext, "basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n");
  openssl({"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
           own + "/key.pem", "-out", own + "/.req.csr", "-subj", "/O=hx lab/CN=" + o.name},
          own);
  chmod((own + "/key.pem").c_str(), 0600);
  openssl({"x509", "-req", "-in", own + "/.req.csr", "-CA", o.dir + "/identity_ca.pem", "-CAkey",
           o.dir + "/identity_ca.key", "-CAcreateserial", "-CAserial", o.dir + "/identity_ca.srl", "-out",
           own + "/cert.pem", "-days", std::to_string(o.days), "-sha256", "-extfile", ext},
          own);
  fs::remove(own + "/.req.csr");
  fs::remove(ext);
  // The subject exactly as Fast DDS compares it (RFC 2253).
  std::string subject = openssl({"x509", "-in", own + "/cert.pem", "-noout", "-subject", "-nameopt", "RFC2253"}, own);
  subject = subject.substr(subject.find('=') + 1);
  while (!subject.empty() && (subject.back() == '\n' || subject.back() == '\r')) subject.pop_back();
  const security::Role granted = security::for_devices(*role, o.glove, o.platform);
  write_file(own + "/permissions.xml", security::permissions_xml(o.name, subject, granted, iso_time(-3600),
                                                                 iso_time(int64_t(o.days) * 86400), domains));
  sign(o.dir, own + "/permissions.xml", own + "/permissions.p7s");
  write_file(own + "/role", o.role + "\n" + (o.glove.empty() ? "" : "glove=" + o.glove + "\n") +
                                (o.platform.empty() ? "" : "platform=" + o.platform + "\n"));
  const std::string devices = (o.glove.empty() ? "" : ", glove " + o.glove) + (o.platform.empty() ? "" : ", platform " + o.platform);
  std::cerr << "hx security: identity '" << o.name << "' (" << subject << "), role " << o.role << devices << ", valid " << o.days
            << " days: " << own << "/{cert.pem,key.pem,permissions.p7s}\n";
  return 0;
}

/// Every identity of `dir` with its GUID prefix, lowest first: of two
/// participants the lower initiates the handshake, and another vendor's
/// client authenticates with a Fast DDS 2.9 one only when it initiates.
int run_guids(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> identities;  // prefix, name
  if (fs::is_directory(dir + "/identities"))
    for (const fs::directory_entry& e : fs::directory_iterator(dir + "/identities"))
      if (const std::string prefix = security::guid_prefix(e.path().string() + "/cert.pem"); !prefix.empty())
        identities.emplace_back(prefix, e.path().filename().string());
  if (identities.empty()) throw std::runtime_error("hx security: no identity in " + dir + "/identities (hx security add)");
  std::sort(identities.begin(), identities.end());
  for (const auto& [prefix, name] : identities) {
    const std::string role = security::role_of(dir, name);
    std::cout << prefix << "  " << name << (role.empty() ? "" : " (role " + role + ")") << "\n";
  }
  std::cerr << "hx security: the first 6 bytes of each identity's GUID, fixed by its name. Of two participants the "
               "lower initiates the authentication handshake; another vendor's secure client (Cyclone DDS 0.10) "
               "authenticates with a Fast DDS 2.9 participant only when it initiates: name it so that it is listed "
               "above every hx identity it talks to (docs/security.md, \"Other vendors' secure clients\")\n";
  return 0;
}

int run_roles() {
  for (const security::Role& r : security::roles()) {
    std::cout << r.name << ": " << r.description << "\n  publishes:";
    if (r.publishes.empty()) std::cout << " nothing";
    for (const std::string& t : r.publishes) std::cout << " " << t;
    std::cout << "\n  reads:";
    for (const std::string& t : r.subscribes) std::cout << " " << t;
    std::cout << "\n";
  }
  return 0;
}

}  // namespace

void add_security_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "security", "DDS Security for a lab: certificate authorities, identities and their grants (docs/security.md)");
  cmd->require_subcommand(1);
  auto init = std::make_shared<SecurityOptions>();
  init->days = 3650;
  CLI::App* i = cmd->add_subcommand(
      "init", "Create DIR: an identity CA, a permissions CA and the signed governance (who may join which "
              "domains; control topics encrypted, diagnostics signed)");
  i->add_option("dir", init->dir, "The new security directory")->required();
  i->add_option("--days", init->days, "Validity of the CAs and the governance")->capture_default_str()->check(
      CLI::Range(1, 36500));
  i->add_option("--protection", init->protection,
                "How the hx topics are protected (diagnostics are signed either way): encrypt = payload encrypted "
                "and submessages signed (no replay); payload = payload encrypted only, about half the cost per "
                "hop, without replay protection; sign = signed, readable on the wire (docs/security.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"encrypt", "payload", "sign"}));
  CLI::Option* domain =
      i->add_option("--domain", init->domain,
                    "The lab's one DDS domain id: the governance and every permissions document name only it")
          ->check(CLI::Range(0, security::kMaxDomainId));
  i->add_option("--domains", init->domains,
                "The DDS domain ids the lab may use: N, A-B or a list (7,42,100-103), 0-232 (default: 0-230, "
                "every id that Fast DDS and other vendors' DDS take; docs/security.md, \"Domains\")")
      ->excludes(domain);
  i->callback([init] { exit_code() = run_init(*init); });

  auto add = std::make_shared<SecurityOptions>();
  add->days = 365;
  CLI::App* a = cmd->add_subcommand(
      "add", "Issue identity NAME (key, certificate) with the signed permissions of ROLE; a node's identity is its "
             "name (cable_gateway, tension_solver, ...), the tools' is 'observer'");
  a->add_option("dir", add->dir, "The security directory (hx security init)")->required()->check(CLI::ExistingDirectory);
  a->add_option("name", add->name, "The identity (a node's name, or a client's)")->required();
  a->add_option("--role", add->role, "Its grants (hx security roles)")->required();
  a->add_option("--days", add->days, "Validity of the certificate and the permissions")->capture_default_str()->check(
      CLI::Range(1, 36500));
  const auto device_name = [](const std::string& name) { return device_name_error(name); };
  a->add_option("--glove", add->glove,
                "Grant only this glove's topics (hx/glove/NAME/..., hx/lookup/NAME/..., hx/scene/NAME/...): the "
                "identity of one glove's gateway or lookup")
      ->check(device_name, "NAME");
  a->add_option("--platform", add->platform,
                "Grant only this platform's topics (hx/cable/NAME/..., hx/scene/NAME/...): the identity of one "
                "platform's gateway or solver")
      ->check(device_name, "NAME");
  a->add_flag("--replace", add->replace, "Issue a new key and certificate for an existing identity (rotation)");
  a->callback([add] { exit_code() = run_add(*add); });

  auto guids_dir = std::make_shared<std::string>();
  CLI::App* g = cmd->add_subcommand(
      "guids", "Every identity of DIR with the start of its GUID, lowest first (the lower of two participants "
               "initiates the handshake: what decides whether another vendor's client authenticates)");
  g->add_option("dir", *guids_dir, "The security directory")->required()->check(CLI::ExistingDirectory);
  g->callback([guids_dir] { exit_code() = run_guids(*guids_dir); });

  CLI::App* r = cmd->add_subcommand("roles", "What each role may publish and read");
  r->callback([] { exit_code() = run_roles(); });
}

}  // namespace hx::cli
