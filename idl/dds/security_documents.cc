#include "dds/security_documents.h"

#include <tinyxml2.h>

#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

#include "util/check.h"

namespace vpr::dds {

namespace xml = tinyxml2;

bool DomainSet::Contains(long domain) const {
  for (const auto& [min, max] : ranges)
    if (domain >= min && domain <= max) return true;
  return false;
}

std::string DomainSet::ToString() const {
  if (ranges.empty()) return "none";
  std::ostringstream s;
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (i) s << ", ";
    const auto& [min, max] = ranges[i];
    s << min;
    if (max == std::numeric_limits<long>::max()) s << "-";
    else if (max != min) s << "-" << max;
  }
  return s.str();
}

std::time_t ParseUtcDateTime(const std::string& text) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return -1;
  std::string rest;
  in >> rest;
  if (!rest.empty() && rest != "Z") return -1;
  return ::timegm(&tm);
}

std::string FormatUtcDateTime(std::time_t t) {
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%d %H:%M:%S UTC");
  return s.str();
}

namespace {

std::string Text(const xml::XMLElement* e) {
  const char* t = e ? e->GetText() : nullptr;
  std::string s = t ? t : "";
  const size_t begin = s.find_first_not_of(" \t\r\n");
  const size_t end = s.find_last_not_of(" \t\r\n");
  return begin == std::string::npos ? "" : s.substr(begin, end - begin + 1);
}

// The document's root <dds><KIND>, or a vpr::Error naming `file`.
const xml::XMLElement* Root(xml::XMLDocument& doc, const std::string& text, const char* kind,
                            const std::string& file) {
  VPR_CHECK(doc.Parse(text.data(), text.size()) == xml::XML_SUCCESS, "DDS-Security document '", file,
            "' is not well-formed XML (line ", doc.ErrorLineNum(), ": ", doc.ErrorStr(), ")");
  const xml::XMLElement* root = doc.RootElement();
  VPR_CHECK(root && std::strcmp(root->Name(), "dds") == 0, "DDS-Security document '", file,
            "' has no <dds> root element");
  const xml::XMLElement* body = root->FirstChildElement(kind);
  VPR_CHECK(body, "DDS-Security document '", file, "' has no <", kind, "> element (is it the right document?)");
  return body;
}

long DomainId(const xml::XMLElement* e, const std::string& file) {
  const std::string t = Text(e);
  char* end = nullptr;
  const long id = std::strtol(t.c_str(), &end, 10);
  VPR_CHECK(!t.empty() && *end == '\0' && id >= 0, "DDS-Security document '", file, "': <", e->Name(), "> '", t,
            "' on line ", e->GetLineNum(), " is not a domain id");
  return id;
}

DomainSet Domains(const xml::XMLElement* domains, const std::string& file, int line) {
  VPR_CHECK(domains, "DDS-Security document '", file, "': the rule on line ", line, " has no <domains>");
  DomainSet set;
  for (const xml::XMLElement* e = domains->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), "id") == 0) {
      const long id = DomainId(e, file);
      set.ranges.emplace_back(id, id);
    } else if (std::strcmp(e->Name(), "id_range") == 0) {
      const xml::XMLElement* min = e->FirstChildElement("min");
      const xml::XMLElement* max = e->FirstChildElement("max");
      VPR_CHECK(min, "DDS-Security document '", file, "': <id_range> on line ", e->GetLineNum(), " has no <min>");
      set.ranges.emplace_back(DomainId(min, file), max ? DomainId(max, file) : std::numeric_limits<long>::max());
    } else {
      Fail("DDS-Security document '", file, "': unexpected <", e->Name(), "> in <domains> on line ", e->GetLineNum());
    }
  }
  return set;
}

}  // namespace

std::vector<DomainSet> GovernedDomains(const std::string& text, const std::string& file) {
  xml::XMLDocument doc;
  const xml::XMLElement* rules = Root(doc, text, "domain_access_rules", file);
  std::vector<DomainSet> out;
  for (const xml::XMLElement* r = rules->FirstChildElement("domain_rule"); r; r = r->NextSiblingElement("domain_rule"))
    out.push_back(Domains(r->FirstChildElement("domains"), file, r->GetLineNum()));
  VPR_CHECK(!out.empty(), "DDS-Security document '", file, "' has no <domain_rule>");
  return out;
}

std::vector<PermissionsGrant> PermissionsGrants(const std::string& text, const std::string& file) {
  xml::XMLDocument doc;
  const xml::XMLElement* permissions = Root(doc, text, "permissions", file);
  std::vector<PermissionsGrant> out;
  for (const xml::XMLElement* g = permissions->FirstChildElement("grant"); g; g = g->NextSiblingElement("grant")) {
    PermissionsGrant grant;
    const char* name = g->Attribute("name");
    grant.name = name ? name : "";
    grant.subject_name = Text(g->FirstChildElement("subject_name"));
    VPR_CHECK(!grant.subject_name.empty(), "DDS-Security document '", file, "': the grant on line ", g->GetLineNum(),
              " has no <subject_name>");
    const xml::XMLElement* validity = g->FirstChildElement("validity");
    VPR_CHECK(validity, "DDS-Security document '", file, "': grant '", grant.name, "' has no <validity>");
    for (auto [tag, field] : {std::pair{"not_before", &grant.not_before}, std::pair{"not_after", &grant.not_after}}) {
      const std::string t = Text(validity->FirstChildElement(tag));
      *field = ParseUtcDateTime(t);
      VPR_CHECK(*field != -1, "DDS-Security document '", file, "': grant '", grant.name, "' has <", tag, "> '", t,
                "', not a date-time YYYY-MM-DDTHH:MM:SS");
    }
    for (const xml::XMLElement* r = g->FirstChildElement("allow_rule"); r; r = r->NextSiblingElement("allow_rule"))
      grant.allow_domains.push_back(Domains(r->FirstChildElement("domains"), file, r->GetLineNum()));
    grant.default_action = Text(g->FirstChildElement("default"));
    out.push_back(std::move(grant));
  }
  VPR_CHECK(!out.empty(), "DDS-Security document '", file, "' has no <grant>");
  return out;
}

namespace {
// "CN=a, O=b" -> {"CN=a", "O=b"}: split at every comma, blanks around each attribute trimmed.
std::vector<std::string> Attributes(const std::string& name) {
  std::vector<std::string> out;
  std::stringstream in(name);
  for (std::string a; std::getline(in, a, ',');) {
    const size_t b = a.find_first_not_of(' '), e = a.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : a.substr(b, e - b + 1));
  }
  return out;
}
}  // namespace

bool SameDistinguishedName(const std::string& a, const std::string& b) { return Attributes(a) == Attributes(b); }

}  // namespace vpr::dds
