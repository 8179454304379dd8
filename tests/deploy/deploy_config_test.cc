// The shipped config files (deploy/config/*.toml) load into the services' options through their real
// command lines, with every key a flag (an unknown key would be refused), and the systemd units
// carry the file instead of the settings.
#include <gtest/gtest.h>

#include "extractor/extractor_flags.h"
#include "matcher_flags.h"
#include "testing/command_line_testing.h"
#include "testing/test_support.h"

#if !defined(VPR_DEPLOY_DIR)
#error "VPR_DEPLOY_DIR must be defined by the build"
#endif

namespace vpr {
namespace {

// The ExecStart line of a unit, continuation lines joined.
std::string ExecStart(const std::string& unit) {
  const std::string text = vpr::testing::ReadTextFile(unit);
  const size_t start = text.find("\nExecStart=");
  if (start == std::string::npos) return "";
  std::string line;
  for (size_t i = start + 1; i < text.size() && text[i] != '\n'; ++i) {
    if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == '\n') {
      ++i;
      continue;
    }
    line += text[i];
  }
  return line;
}

class DeployConfig : public ::testing::Test {
 protected:
  // The files the config names live under /etc and /var/lib on a deployed machine; here the
  // command line points them at files of the test (a flag overrides its key).
  std::vector<std::string> Local(std::vector<std::string> more) {
    std::vector<std::string> args = {"--vocab", dir_.Write("v.vocab", "x"), "--dds-profiles",
                                     std::string(VPR_DEPLOY_DIR) + "/dds/lan.xml"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  vpr::testing::TempDir dir_;
};

TEST_F(DeployConfig, MatcherConfigLoads) {
  const matcher::MatcherOptions o =
      vpr::testing::ParseFlags("vpr-matcher", &matcher::AddMatcherFlags,
                               Local({"--config", std::string(VPR_DEPLOY_DIR) + "/config/vpr-matcher.toml",
                                      "--database", dir_.File("refs.vprdb"), "--id", "host-matcher"}));
  EXPECT_EQ(o.dds.profile, "lan");
  EXPECT_EQ(o.dds.domain, 0);
  EXPECT_EQ(o.matcher_id, "host-matcher");
  EXPECT_FALSE(o.half_precision);
  EXPECT_EQ(o.database_path, dir_.File("refs.vprdb"));
  ProcessLog().SetLevel(LogLevel::kInfo);
}

TEST_F(DeployConfig, ExtractorConfigLoadsWithItsCamera) {
  const extractor::ExtractorOptions o =
      vpr::testing::ParseFlags("vpr-extractor", &extractor::AddExtractorFlags,
                               Local({"--config", std::string(VPR_DEPLOY_DIR) + "/config/vpr-extractor.toml"}));
  ASSERT_EQ(o.inputs.size(), 1u);
  EXPECT_EQ(o.inputs[0].Label(), "robot1-camera (dds camera, query)");
  EXPECT_EQ(o.inputs[0].location, "camera");
  EXPECT_EQ(o.dds.profile, "lan");
  EXPECT_EQ(o.queue, 4);
  EXPECT_EQ(o.stats_interval_ms, 60000);
  ProcessLog().SetLevel(LogLevel::kInfo);
}

TEST(DeployUnits, CarryTheConfigFileNotTheSettings) {
  EXPECT_EQ(ExecStart(std::string(VPR_DEPLOY_DIR) + "/systemd/vpr-matcher.service"),
            "ExecStart=/usr/local/bin/vpr-matcher --config /etc/vpr/vpr-matcher.toml --id %H-matcher");
  EXPECT_EQ(ExecStart(std::string(VPR_DEPLOY_DIR) + "/systemd/vpr-extractor.service"),
            "ExecStart=/usr/local/bin/vpr-extractor --config /etc/vpr/vpr-extractor.toml");
}

}  // namespace
}  // namespace vpr
