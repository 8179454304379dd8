// What vpr reads of the DDS-Security governance and permissions documents (OMG DDS-Security 1.1,
// 9.4.1.2 and 9.4.1.3) to refuse, before Fast DDS sees them, credentials it would reject without a word:
// the domains each governs or grants, the grants' subjects and validity. The signature is checked
// elsewhere (credential_check.cc); these parse the signed XML content.
#pragma once

#include <ctime>
#include <string>
#include <utility>
#include <vector>

namespace vpr::dds {

// A <domains> element: ids and inclusive id ranges (a range without <max> is open-ended).
struct DomainSet {
  std::vector<std::pair<long, long>> ranges;
  bool Contains(long domain) const;
  std::string ToString() const;  // "0-232", "7, 9-12"; "none" when empty
};

// One <grant> of a permissions document.
struct PermissionsGrant {
  std::string name;
  std::string subject_name;          // as written (RFC 2253)
  std::time_t not_before = 0;        // <validity>, UTC
  std::time_t not_after = 0;
  std::vector<DomainSet> allow_domains;  // the <domains> of each <allow_rule>
  std::string default_action;        // ALLOW | DENY
};

// The <domains> of each <domain_rule> of a governance document. Throws vpr::Error naming `file`
// (the document the XML came from) when it does not parse or lacks the elements Fast DDS requires.
std::vector<DomainSet> GovernedDomains(const std::string& xml, const std::string& file);

// Every grant of a permissions document; throws vpr::Error naming `file` as above.
std::vector<PermissionsGrant> PermissionsGrants(const std::string& xml, const std::string& file);

// Whether two distinguished names in RFC 2253 form name the same subject as Fast DDS 2.9.1 matches a
// grant to a certificate (measured): the same type=value attributes in the same order, blanks around
// each attribute ignored; another order, blanks around '=' or another letter case do not match.
bool SameDistinguishedName(const std::string& a, const std::string& b);

// "2026-12-17T13:56:26" (optionally with a trailing Z), read as UTC; -1 when malformed.
std::time_t ParseUtcDateTime(const std::string& text);
std::string FormatUtcDateTime(std::time_t t);

}  // namespace vpr::dds
