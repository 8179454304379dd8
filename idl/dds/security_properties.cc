#include "dds/security_properties.h"

#include <algorithm>

#include "util/check.h"

namespace vpr::dds {

namespace {

const std::string kAuth = "dds.sec.auth.builtin.PKI-DH.";
const std::string kAccess = "dds.sec.access.builtin.Access-Permissions.";

// (property, member) of every file property.
struct FileProperty {
  std::string name;
  std::string SecurityFiles::*file;
  bool required;
};
const std::vector<FileProperty>& FileProperties() {
  static const std::vector<FileProperty> all = {
      {kAuth + "identity_ca", &SecurityFiles::identity_ca, true},
      {kAuth + "identity_certificate", &SecurityFiles::certificate, true},
      {kAuth + "private_key", &SecurityFiles::private_key, true},
      {kAuth + "identity_crl", &SecurityFiles::revocation_list, false},
      {kAccess + "permissions_ca", &SecurityFiles::permissions_ca, true},
      {kAccess + "governance", &SecurityFiles::governance, true},
      {kAccess + "permissions", &SecurityFiles::permissions, true},
  };
  return all;
}

}  // namespace

std::string FileUri(const std::string& absolute_path) { return "file://" + absolute_path; }

void SetSecurityProperties(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  properties.erase(std::remove_if(properties.begin(), properties.end(),
                                  [](const auto& p) { return p.name().rfind("dds.sec.", 0) == 0; }),
                   properties.end());
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  for (const FileProperty& p : FileProperties()) {
    const std::string& path = files.*p.file;
    if (!path.empty()) properties.emplace_back(p.name, FileUri(path));
  }
}

std::optional<SecurityFiles> SecurityFilesOfProfile(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                                                    const std::string& profile) {
  const auto& properties = qos.properties().properties();
  auto value = [&](const std::string& name) -> const std::string* {
    for (const auto& p : properties)
      if (p.name() == name) return &p.value();
    return nullptr;
  };
  if (value("dds.sec.auth.plugin") == nullptr) return std::nullopt;
  SecurityFiles files;
  for (const FileProperty& p : FileProperties()) {
    const std::string* uri = value(p.name);
    if (uri == nullptr) {
      VPR_CHECK(!p.required, "DDS profile '", profile, "' enables DDS-Security but does not set property '", p.name, "'");
      continue;
    }
    VPR_CHECK(uri->rfind("file://", 0) == 0 && uri->size() > 7, "DDS profile '", profile, "': property '", p.name,
              "' is '", *uri, "'; vpr reads only file:// URIs (file:///absolute/path)");
    files.*p.file = uri->substr(7);
  }
  return files;
}

}  // namespace vpr::dds
