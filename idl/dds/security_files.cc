#include "dds/security_files.h"

#include <filesystem>

#include "util/check.h"

namespace vpr::dds {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> SecurityFiles::Required() const {
  return {{identity_ca, "identity CA certificate"},
          {certificate, "participant certificate"},
          {private_key, "participant private key"},
          {permissions_ca, "permissions CA certificate"},
          {governance, "signed governance document"},
          {permissions, "signed permissions document"}};
}

SecurityFiles SecurityFilesIn(const std::string& dir) {
  std::error_code ec;
  VPR_CHECK(fs::is_directory(dir, ec), "DDS-Security folder '", dir,
            "' (--security / $VPR_DDS_SECURITY) is not a folder; create one with deploy/security/make_credentials.sh");
  const fs::path root = fs::absolute(dir).lexically_normal();
  auto in = [&](const char* name) { return (root / name).string(); };
  SecurityFiles files{in(kIdentityCaFile), in(kPermissionsCaFile), in(kGovernanceFile), in(kPermissionsFile),
                      in(kCertificateFile), in(kPrivateKeyFile), ""};
  if (fs::exists(in(kRevocationListFile), ec)) files.revocation_list = in(kRevocationListFile);
  return files;
}

}  // namespace vpr::dds
