// The DDS-Security properties of a participant (Fast DDS's builtin plugins: PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography) from a credentials folder, and back.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <string>

#include "dds/security_files.h"

namespace vpr::dds {

// "file:///abs/path": the only form Fast DDS accepts ("file:/abs/path" is "Unsupported URI format").
std::string FileUri(const std::string& absolute_path);

// Sets the plugins and the file URIs of `files` on `qos`, replacing every dds.sec.* property the XML
// profile may have set.
void SetSecurityProperties(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos);

// The files named by the dds.sec.* properties a profile set itself (a secure profile), so that they are
// checked like a folder's; nullopt when it sets no authentication plugin. Throws vpr::Error naming the
// property when a file is not a file:// URI or a required one is missing.
std::optional<SecurityFiles> SecurityFilesOfProfile(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                                                    const std::string& profile);

}  // namespace vpr::dds
