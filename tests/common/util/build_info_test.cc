#include "util/build_info.h"

#include <gtest/gtest.h>

// VPR_TEST_VERSION and VPR_TEST_NATIVE come from CMake's own variables (tests/common/CMakeLists.txt).
TEST(BuildInfo, ReportsTheConfiguredVersionAndNativeSetting) {
  const vpr::BuildInfo info = vpr::GetBuildInfo();
  EXPECT_EQ(info.version, VPR_TEST_VERSION);
  EXPECT_EQ(info.native_arch, VPR_TEST_NATIVE != 0);
  EXPECT_FALSE(info.compiler.empty());
}

TEST(BuildInfo, VersionLineNamesProgramVersionAndArch) {
  const std::string line = vpr::VersionLine("vpr-matcher");
  EXPECT_EQ(line.rfind(std::string("vpr-matcher ") + VPR_TEST_VERSION + " (", 0), 0u) << line;
  const bool says_native = line.find(", -march=native)") != std::string::npos;
  const bool says_portable = line.find(", portable: no -march=native)") != std::string::npos;
  EXPECT_EQ(says_native, VPR_TEST_NATIVE != 0) << line;
  EXPECT_EQ(says_portable, VPR_TEST_NATIVE == 0) << line;
}
