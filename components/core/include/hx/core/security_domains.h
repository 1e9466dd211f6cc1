// The DDS domain ids that a lab's governance and permissions name
// (docs/security.md, "Domains"): `hx security init --domain N` or
// `--domains LIST` chooses them once, writes them to DIR/domains, and
// `hx security add` names the same ones in every permissions document.
//
//   "0-230"  (the default)   "7"   "7,42"   "7,100-103"
//
// Fast DDS 2.9 takes domain ids 0-232 (its port mapping: --domain checks
// the same). Another vendor's access control may stop earlier: Debian's
// Cyclone DDS 0.10 refuses the whole governance ("Can not parse governance
// file", code 137) or permissions (code 138) when a range goes past 230.
// So the default is every domain both take; 231 and 232 are accepted, and
// `hx security init` says that other vendors will refuse the documents.
// No DDS here: the CLI, the participant's check and the unit test share it.
#pragma once

#include <string>
#include <vector>

namespace hx::security {

/// The largest domain id Fast DDS 2.9 maps to ports.
inline constexpr int kMaxDomainId = 232;
/// The largest domain id that Cyclone DDS 0.10's access control parses.
inline constexpr int kMaxPortableDomainId = 230;

/// Domain ids `first` to `last`, both included (`first == last`: one id).
struct DomainRange {
  int first = 0;
  int last = 0;
  bool operator==(const DomainRange& o) const { return first == o.first && last == o.last; }
};

/// The domain ids of a lab, in the order given (no two ranges overlap).
struct Domains {
  std::vector<DomainRange> ranges;
};

/// 0-230: every domain id that Fast DDS and Cyclone DDS both take.
Domains default_domains();
/// One domain id.
Domains single_domain(int domain_id);
/// "7", "0-230", "7,42,100-103" (spaces around items allowed). Throws
/// std::invalid_argument naming `source` (the option or the file) and the
/// offending value: not a number, a range backwards, overlapping another,
/// or an id outside 0-232.
Domains parse_domains(const std::string& text, const std::string& source);
/// The text parse_domains reads back: "0-230", "7,42".
std::string domains_text(const Domains& domains);
/// `<domains>` of a governance domain_rule or a permissions allow_rule:
/// `<id>7</id>` for one id, `<id_range><min>0</min><max>230</max></id_range>` for a range.
std::string domains_xml(const Domains& domains);
bool contains(const Domains& domains, int domain_id);
/// Whether every id is at most kMaxPortableDomainId (other vendors parse the documents).
bool portable(const Domains& domains);

}  // namespace hx::security
