#include "dds/dds_flags.h"

#include "util/flag_checks.h"

namespace vpr::dds {

void AddDdsFlags(CLI::App& app, DdsOptions* options) {
  app.add_option("--domain", options->domain, "DDS domain id; every process of one deployment uses the same")
      ->type_name("N")
      ->check(InRange(0, kMaxDomainId))
      ->group("DDS");
  app.add_option("--dds-profiles", options->profiles_file,
                 "Fast DDS XML profiles (default $VPR_DDS_PROFILES, else deploy/dds/loopback.xml)")
      ->type_name("FILE")
      ->check(InputFile())
      ->group("DDS");
  app.add_option("--dds-profile", options->profile, "participant profile in that file: loopback, lan, ds_client, ...")
      ->type_name("NAME")
      ->group("DDS");
}

}  // namespace vpr::dds
