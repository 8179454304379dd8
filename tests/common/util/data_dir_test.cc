#include "util/data_dir.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cnn/model_spec.h"

namespace fs = std::filesystem;

// Where CMake put this test executable and the build tree's data links (tests/common/CMakeLists.txt).
#ifndef VPR_TEST_EXE_DIR
#error "VPR_TEST_EXE_DIR must be defined by CMake"
#endif

TEST(DataDir, ExecutableDirIsWhereCMakeBuiltTheTest) {
  EXPECT_TRUE(fs::equivalent(vpr::ExecutableDir(), VPR_TEST_EXE_DIR));
}

TEST(DataDir, BuildTreeFindsTheSourceDeployFolders) {
  const std::string dds = vpr::DataDir("dds");
  EXPECT_TRUE(fs::equivalent(dds, VPR_TEST_BUILD_DATA_DIR "/dds")) << dds;
  EXPECT_TRUE(fs::equivalent(fs::path(dds) / "loopback.xml", VPR_TEST_SOURCE_DIR "/deploy/dds/loopback.xml"));
  EXPECT_TRUE(fs::equivalent(vpr::DataDir("models"), VPR_TEST_SOURCE_DIR "/deploy/models"));
}

TEST(DataDir, MissingFolderNamesTheInstalledPlace) {
  // Nothing called share/vpr/no_such_data above the test: the answer is where an install would put it.
  const fs::path expected = fs::path(VPR_TEST_EXE_DIR).parent_path() / "share/vpr/no_such_data";
  EXPECT_EQ(vpr::DataDir("no_such_data"), expected.string());
}

TEST(DataDir, ModelSpecsFromTheDataDirUnlessTheEnvironmentSaysOtherwise) {
  const char* saved = std::getenv("VPR_MODEL_SPECS");
  const std::string restore = saved ? saved : "";
  ::unsetenv("VPR_MODEL_SPECS");
  EXPECT_TRUE(fs::equivalent(vpr::ModelSpecDir(), VPR_TEST_SOURCE_DIR "/deploy/models"));
  size_t shipped = 0;
  for (const auto& entry : fs::directory_iterator(VPR_TEST_SOURCE_DIR "/deploy/models"))
    shipped += entry.path().extension() == ".model";
  EXPECT_EQ(vpr::ListModelSpecs().size(), shipped);
  ::setenv("VPR_MODEL_SPECS", "/nonexistent/specs", 1);
  EXPECT_EQ(vpr::ModelSpecDir(), "/nonexistent/specs");
  if (saved) ::setenv("VPR_MODEL_SPECS", restore.c_str(), 1); else ::unsetenv("VPR_MODEL_SPECS");
}
