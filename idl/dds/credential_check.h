// Checks a participant's DDS-Security credentials before Fast DDS sees them. Fast DDS refuses bad
// access-control files without a word ("Problem creating RTPSParticipant"), so vpr refuses them first,
// naming the file and what is wrong with it (docs/security.md, "Checks at start").
#pragma once

#include <ctime>
#include <string>

#include "dds/security_files.h"

namespace vpr::dds {

// What the credentials say about the participant (for log lines and tests).
struct CheckedCredentials {
  std::string subject;       // the certificate's subject, RFC 2253
  std::string serial;        // its serial number, hex
  std::time_t not_after = 0;  // the earlier end of the certificate's and the grant's validity
  std::string grant;         // the name of the grant for that subject
};

// Throws vpr::Error naming the missing or invalid file unless, at time `now`: every file exists and
// parses; the certificate chains to the identity CA, is within its validity period and not in the
// revocation list (when there is one, itself signed by the identity CA and current); the key is the
// certificate's and not readable by every user; the governance and permissions documents verify
// against the permissions CA; the governance covers `domain`; a grant names the certificate's
// subject, is within its validity period and allows `domain`.
CheckedCredentials CheckCredentials(const SecurityFiles& files, int domain, std::time_t now = std::time(nullptr));

}  // namespace vpr::dds
