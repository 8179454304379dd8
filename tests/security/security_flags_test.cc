// `--security DIR` of the executables (vpr-matcher, vpr-extractor, the vpr DDS commands) reaches
// their participants: given a credentials folder that lacks its key, each exits 1 naming the file,
// before any DDS traffic. The real executables run as child processes.
#include <gtest/gtest.h>

#include <random>

#include "io/vocabulary_file.h"
#include "security_testing.h"
#include "testing/dds_domain.h"

namespace vpr::security_testing {
namespace {

class SecurityFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveOpenssl()) GTEST_SKIP() << "openssl not found (Debian: openssl)";
    ASSERT_TRUE(Deployments::Get().ok());
    dir_ = CopyOf(Deployments::Get().Participant("main", "m1"), tmp_);
    fs::remove(dir_ + "/key.pem");
    // A vocabulary for the shipped default model (the extractor looks its spec up; its network is
    // loaded only later, by the workers).
    std::mt19937 rng(3);
    std::normal_distribution<float> normal;
    std::vector<float> centroids(16 * 8);
    for (float& c : centroids) c = normal(rng);
    Vocabulary v(VocabularyInfo{"squeezenet1.1_places365", "fire6/concat", 4, 1.f}, 16, 8, std::move(centroids));
    vocab_ = tmp_ / "test.vocab";
    WriteVocabulary(vocab_, v);
    fs::create_directories(tmp_ / "images");
  }

  // Runs `exe args...`; expects exit code 1 with the missing key named.
  void ExpectRefusedNamingTheKey(const std::string& exe, const std::vector<std::string>& args) {
    vpr::testing::ChildProcess p(exe, args);
    const std::optional<int> code = p.WaitExit(Millis(60000));
    EXPECT_EQ(code, 1) << p.Output();
    EXPECT_NE(p.Output().find("'" + dir_ + "/key.pem' is missing"), std::string::npos) << p.Output();
  }

  TempDir tmp_;
  std::string dir_, vocab_;
};

TEST_F(SecurityFlags, MatcherRefusesToStartNamingTheMissingFile) {
  ExpectRefusedNamingTheKey(VPR_MATCHER_EXE, {"--vocab", vocab_, "--domain",
                                              std::to_string(vpr::testing::ClaimTestDomain()), "--security", dir_});
}

TEST_F(SecurityFlags, ExtractorRefusesToStartNamingTheMissingFile) {
  ExpectRefusedNamingTheKey(VPR_EXTRACTOR_EXE,
                            {"--vocab", vocab_, "--images", tmp_ / "images", "--domain",
                             std::to_string(vpr::testing::ClaimTestDomain()), "--security", dir_, "--exit-when-done"});
}

TEST_F(SecurityFlags, VprStatusRefusesToStartNamingTheMissingFile) {
  ExpectRefusedNamingTheKey(VPR_CLI_EXE, {"status", "--domain", std::to_string(vpr::testing::ClaimTestDomain()),
                                          "--security", dir_, "--timeout-ms", "300"});
}

}  // namespace
}  // namespace vpr::security_testing
