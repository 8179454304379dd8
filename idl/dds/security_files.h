// The files of a DDS-Security credentials folder, under fixed names (deploy/security/make_credentials.sh
// writes them into participants/NAME/; docs/security.md, "Files"). `--security DIR` names the folder.
#pragma once

#include <string>
#include <vector>

namespace vpr::dds {

inline constexpr const char* kIdentityCaFile = "identity_ca.pem";        // CA of every participant certificate
inline constexpr const char* kPermissionsCaFile = "permissions_ca.pem";  // CA that signs the two documents
inline constexpr const char* kGovernanceFile = "governance.p7s";         // domain-wide protection rules (signed)
inline constexpr const char* kPermissionsFile = "permissions.p7s";       // this participant's grants (signed)
inline constexpr const char* kCertificateFile = "cert.pem";              // this participant's certificate
inline constexpr const char* kPrivateKeyFile = "key.pem";                // its private key (unencrypted, not world-readable)
inline constexpr const char* kRevocationListFile = "identity_crl.pem";   // revoked certificates (optional)

// Absolute paths of the credentials of one participant.
struct SecurityFiles {
  std::string identity_ca;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
  std::string certificate;
  std::string private_key;
  std::string revocation_list;  // "" = none (no certificate is checked against a revocation list)

  // (path, what it is) of every file that must exist, in the order they are checked.
  std::vector<std::pair<std::string, std::string>> Required() const;
};

// The files of folder `dir`, made absolute; the revocation list only when the folder has one.
// Throws vpr::Error when `dir` is not a folder.
SecurityFiles SecurityFilesIn(const std::string& dir);

}  // namespace vpr::dds
