#include "dds/dds_flags.h"

#include <cstdlib>
#include <filesystem>

#include "dds/topics.h"
#include "util/check.h"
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

// --domain, whose default is ROS 2's $ROS_DOMAIN_ID (CLI11 reads the variable when the flag is not
// given and checks it alike): a bad value names the variable when it is the variable's.
CLI::Validator DomainId() {
  CLI::Validator range = InRange(0, kMaxDomainId);
  return CLI::Validator(
      [range](std::string& value) -> std::string {
        std::string error = range(value);
        const char* env = std::getenv(kDomainIdVariable);
        if (!error.empty() && env != nullptr && value == env)
          error += std::string(" (from $") + kDomainIdVariable + "; --domain N overrides it)";
        return error;
      },
      "", "DDS domain id");
}

// --namespace: ROS 2's name rules (dds/topics.h), checked while parsing.
CLI::Validator TopicNamespace() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          CheckNamespace(value);
        } catch (const Error& e) {
          return e.what();
        }
        return "";
      },
      "", "ROS 2 namespace");
}

}  // namespace

void AddDdsFlags(CLI::App& app, DdsOptions* options) {
  app.add_option("--domain", options->domain,
                 "DDS domain id; every process of one deployment uses the same (default $ROS_DOMAIN_ID, else 0)")
      ->type_name("N")
      ->envname(kDomainIdVariable)
      ->check(DomainId())
      ->group("DDS");
  app.add_option("--namespace", options->topic_namespace,
                 "ROS 2 namespace of the vpr topics: rt/NS/vpr/... (two maps on one domain; default none)")
      ->type_name("NS")
      ->check(TopicNamespace())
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
