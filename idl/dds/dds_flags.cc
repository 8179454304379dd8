#include "dds/dds_flags.h"

#include <filesystem>

#include "util/flag_checks.h"

namespace vpr::dds {

namespace {

// --security: a credentials folder, or "none" (unsecured even when $VPR_DDS_SECURITY is set). The files in it
// are checked when the participant is made (dds/credential_check.h), naming the one that is wrong.
CLI::Validator SecurityFolder() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::error_code ec;
        if (value == "none" || std::filesystem::is_directory(value, ec)) return "";
        return "DDS-Security folder '" + value +
               "' is not a folder; create one with deploy/security/make_credentials.sh (or 'none': unsecured)";
      },
      "", "DDS-Security folder");
}

}  // namespace

void AddDdsFlags(CLI::App& app, DdsOptions* options) {
  app.add_option("--domain", options->domain, "DDS domain id; every process of one deployment uses the same")
      ->type_name("N")
      ->check(InRange(0, kMaxDomainId))
      ->group("DDS");
  app.add_option("--dds-profiles", options->profiles_file,
                 "Fast DDS XML profiles (default $VPR_DDS_PROFILES, else loopback.xml in <prefix>/share/vpr/dds)")
      ->type_name("FILE")
      ->check(InputFile())
      ->group("DDS");
  app.add_option("--dds-profile", options->profile, "participant profile in that file: loopback, lan, ds_client, ...")
      ->type_name("NAME")
      ->group("DDS");
  app.add_option("--security", options->security_dir,
                 "DDS-Security credentials folder (default $VPR_DDS_SECURITY, else unsecured; 'none' = unsecured; "
                 "docs/security.md)")
      ->type_name("DIR")
      ->check(SecurityFolder())
      ->group("DDS");
}

}  // namespace vpr::dds
