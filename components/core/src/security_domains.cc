#include "hx/core/security_domains.h"

#include <cctype>
#include <stdexcept>

namespace hx::security {

namespace {

[[noreturn]] void refuse(const std::string& source, const std::string& text, const std::string& reason) {
  throw std::invalid_argument(source + ": domains '" + text + "': " + reason +
                              " (expected domain ids 0-" + std::to_string(kMaxDomainId) +
                              " as N, A-B or a comma-separated list, e.g. 7 or 0-230 or 7,42)");
}

std::string trimmed(const std::string& s) {
  std::size_t begin = 0, end = s.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1]))) --end;
  return s.substr(begin, end - begin);
}

int domain_id(const std::string& item, const std::string& source, const std::string& text) {
  const std::string digits = trimmed(item);
  if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
    refuse(source, text, "'" + digits + "' is not a domain id");
  const int id = std::stoi(digits);
  if (id > kMaxDomainId)
    refuse(source, text, "domain id " + digits + " is above " + std::to_string(kMaxDomainId) +
                             ", the largest Fast DDS takes");
  return id;
}

}  // namespace

Domains default_domains() { return Domains{{DomainRange{0, kMaxPortableDomainId}}}; }

Domains single_domain(int id) { return Domains{{DomainRange{id, id}}}; }

Domains parse_domains(const std::string& text, const std::string& source) {
  Domains out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    DomainRange range;
    range.first = domain_id(item.substr(0, dash), source, text);
    range.last = dash == std::string::npos ? range.first : domain_id(item.substr(dash + 1), source, text);
    if (range.last < range.first) refuse(source, text, "range '" + trimmed(item) + "' runs backwards");
    for (const DomainRange& other : out.ranges)
      if (range.first <= other.last && other.first <= range.last)
        refuse(source, text, "'" + trimmed(item) + "' overlaps " + domains_text(Domains{{other}}));
    out.ranges.push_back(range);
    start = comma + 1;
  }
  return out;
}

std::string domains_text(const Domains& domains) {
  std::string out;
  for (const DomainRange& r : domains.ranges) {
    if (!out.empty()) out += ",";
    out += std::to_string(r.first);
    if (r.last != r.first) out += "-" + std::to_string(r.last);
  }
  return out;
}

std::string domains_xml(const Domains& domains) {
  std::string out = "<domains>";
  for (const DomainRange& r : domains.ranges) {
    if (r.first == r.last)
      out += "<id>" + std::to_string(r.first) + "</id>";
    else
      out += "<id_range><min>" + std::to_string(r.first) + "</min><max>" + std::to_string(r.last) + "</max></id_range>";
  }
  return out + "</domains>";
}

bool contains(const Domains& domains, int id) {
  for (const DomainRange& r : domains.ranges)
    if (r.first <= id && id <= r.last) return true;
  return false;
}

bool portable(const Domains& domains) {
  for (const DomainRange& r : domains.ranges)
    if (r.last > kMaxPortableDomainId) return false;
  return true;
}

}  // namespace hx::security
