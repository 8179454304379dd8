// `vpr enrol | query | status | save` run as processes against the real vpr-matcher, with descriptor
// files (the route that needs no network model), and the error when no matcher answers.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/descriptor_file.h"
#include "matcher_fixture.h"

#ifndef VPR_CLI_EXE
#error "VPR_CLI_EXE (the path of vpr) must be defined by the build"
#endif

namespace vpr::matcher_testing {
namespace {

class MatcherCliTest : public MatcherFixture {
 protected:
  // Runs `vpr args...`, returns its exit code; its output is in `output`.
  int Vpr(const std::vector<std::string>& args, std::string* output) {
    const std::string log = dir_.File("vpr_" + std::to_string(runs_++) + ".log");
    ChildProcess p(VPR_CLI_EXE, args, log);
    const std::optional<int> code = p.WaitExit(kTimeout * 2);
    *output = p.Output();
    EXPECT_TRUE(code.has_value()) << "vpr " << args.front() << " did not finish: " << *output;
    return code.value_or(-1);
  }
  std::vector<std::string> Dds() const { return {"--domain", std::to_string(domain_), "--timeout-ms", "15000"}; }
  static bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

  int runs_ = 0;
};

TEST_F(MatcherCliTest, EnrolQueryStatusSave) {
  const std::string db = dir_.File("cli.vprdb");
  StartMatcher({"--database", db, "--decide-on", "cosine", "--threshold", "0.5"});
  std::mt19937 rng(31);
  DescriptorSet refs{vocabulary_.id, "global", 32, 8, {}, {}, "", {}};
  for (int i = 0; i < 6; ++i) {
    refs.names.push_back("Image00" + std::to_string(i) + ".jpg");
    refs.descriptors.push_back(RandomDescriptor(32, 8, 6, rng));
  }
  WriteDescriptorSet(dir_.File("night.vdesc"), refs);
  DescriptorSet queries{vocabulary_.id, "global", 32, 8, {"q1.jpg", "q4.jpg"}, {}, "", {}};
  queries.descriptors.push_back(Perturbed(refs.descriptors[1], 0.02f, rng));
  queries.descriptors.push_back(Perturbed(refs.descriptors[4], 0.02f, rng));
  WriteDescriptorSet(dir_.File("day.vdesc"), queries);

  std::string out;
  std::vector<std::string> args{"enrol", "--descriptors", dir_.File("night.vdesc")};
  for (const auto& a : Dds()) args.push_back(a);
  ASSERT_EQ(Vpr(args, &out), 0) << out;
  // Source defaults to the file name; ids start at 1.
  EXPECT_TRUE(Has(out, "enrolled 6 references as source 'night' into matcher 'test-matcher' (ids 1..6); database size 6"))
      << out;
  // Each one confirmed by the matcher's answer (the summary the extractor prints).
  EXPECT_TRUE(Has(out, "  night enrolments: stored 6 (duplicates already stored 0), rejected 0, unconfirmed 0, failed 0\n"
                       "  every one of the 6 frames was stored or answered\n"))
      << out;

  args = {"query", "--descriptors", dir_.File("day.vdesc"), "--top-k", "2"};
  for (const auto& a : Dds()) args.push_back(a);
  ASSERT_EQ(Vpr(args, &out), 0) << out;
  // Reference i + 1 is frame i, named refs.names[i]; the scores are those computed offline.
  std::map<ReferenceId, VladDescriptor> by_id;
  for (int i = 0; i < 6; ++i) by_id[i + 1] = refs.descriptors[i];
  for (int q = 0; q < 2; ++q) {
    const std::vector<ExpectedMatch> e = ExpectedTopK(queries.descriptors[q], by_id, 2);
    const int frame = static_cast<int>(e[0].id) - 1;
    char line[256];
    // No signatures in these files: score = cosine, no inliers; decided on the cosine (--decide-on cosine).
    std::snprintf(line, sizeof line,
                  "%s: best reference %llu (source 'night' frame %d, %s) score %.4f (cosine %.4f, 0 inliers) -> %s "
                  "(cosine %.4f %s 0.5000)",
                  queries.names[q].c_str(), static_cast<unsigned long long>(e[0].id), frame,
                  refs.names[frame].c_str(), e[0].score, e[0].score, e[0].score >= 0.5f ? "known place" : "new place",
                  e[0].score, e[0].score >= 0.5f ? ">=" : "<");
    EXPECT_TRUE(Has(out, line)) << "expected '" << line << "' in\n" << out;
    std::snprintf(line, sizeof line, "    #2 reference %llu (", static_cast<unsigned long long>(e[1].id));
    EXPECT_TRUE(Has(out, line)) << "expected '" << line << "' in\n" << out;
  }
  EXPECT_EQ(ExpectedTopK(queries.descriptors[0], by_id, 1)[0].id, 2u);
  EXPECT_EQ(ExpectedTopK(queries.descriptors[1], by_id, 1)[0].id, 5u);

  args = {"status"};
  for (const auto& a : Dds()) args.push_back(a);
  ASSERT_EQ(Vpr(args, &out), 0) << out;
  // One line per matcher; an unsharded one is shard 0 of 1.
  EXPECT_TRUE(Has(out, "matcher test-matcher shard 0 of 1 participant ")) << out;
  EXPECT_TRUE(Has(out, ": vocabulary " + vocabulary_.id + " (V=32, K=8), database_size 6, queries ")) << out;
  EXPECT_TRUE(Has(out, ", enrolments 6, duplicates 0, not_mine 0, rejected 0, refused_samples 0, "
                      "refused_participants 0, latency_ms p50 "))
      << out;
  // journal_bytes: the journal file's size on disk (nothing was written since the enrolments).
  EXPECT_TRUE(Has(out, ", journal_bytes " + std::to_string(std::filesystem::file_size(db + ".journal")) + ", "))
      << out;
  EXPECT_FALSE(Has(out, "total:")) << "a total line for a single matcher: " << out;

  args = {"save"};
  for (const auto& a : Dds()) args.push_back(a);
  ASSERT_EQ(Vpr(args, &out), 0) << out;
  EXPECT_TRUE(Has(out, "matcher 'test-matcher' saved its database (6 references)")) << out;
  EXPECT_TRUE(std::filesystem::exists(db));
}

TEST_F(MatcherCliTest, RefusedDescriptorsFailTheCommand) {
  StartMatcher();
  // A descriptor file of another vocabulary: the matcher refuses, vpr exits 1 naming the file entry.
  const TestVocabulary other = WriteTestVocabulary(dir_.File("other.vocab"), 32, 8, 99);
  std::mt19937 rng(32);
  DescriptorSet refs{other.id, "global", 32, 8, {"a.jpg"}, {RandomDescriptor(32, 8, 4, rng)}, "", {}};
  WriteDescriptorSet(dir_.File("other.vdesc"), refs);
  std::string out;
  const std::string not_stored = dir_.File("other.not_stored.csv");
  std::vector<std::string> args{"enrol", "--descriptors", dir_.File("other.vdesc"), "--not-stored", not_stored};
  for (const auto& a : Dds()) args.push_back(a);
  EXPECT_EQ(Vpr(args, &out), 1) << out;
  const std::string reason = "descriptor made with vocabulary '" + other.id + "'";
  EXPECT_TRUE(Has(out, "enrolled 0 of 1 references as source 'other'\n")) << out;
  EXPECT_TRUE(Has(out, "  other enrolments: stored 0 (duplicates already stored 0), rejected 1, unconfirmed 0, failed 0\n"
                       "  rejected 1: " + reason))
      << out;
  EXPECT_TRUE(Has(out, "  not stored or answered: 1 of 1 frames, listed in " + not_stored)) << out;
  // The not-stored file names the frame, its file and the matcher's reason.
  const std::string csv = vpr::testing::ReadTextFile(not_stored);
  EXPECT_EQ(csv.rfind("source,frame,frame_id,role,outcome,attempts,reason\nother,0,a.jpg,reference,rejected,1,", 0), 0u)
      << csv;
  EXPECT_TRUE(Has(csv, reason)) << csv;
}

TEST_F(MatcherCliTest, LoopClosureFlagsAreUsageErrorsCheckedBeforeConnecting) {
  std::mt19937 rng(33);
  DescriptorSet queries{vocabulary_.id, "global", 32, 8, {"q.jpg"}, {RandomDescriptor(32, 8, 4, rng)}, "", {}};
  WriteDescriptorSet(dir_.File("q.vdesc"), queries);
  std::string out;
  std::vector<std::string> base{"query", "--descriptors", dir_.File("q.vdesc"), "--domain", std::to_string(domain_)};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  EXPECT_EQ(Vpr(with({"--exclude-recent-frames", "5"}), &out), 2) << out;
  EXPECT_TRUE(Has(out, "need --source")) << out;
  EXPECT_EQ(Vpr(with({"--source", "r", "--exclude-recent-frames", "-3"}), &out), 2) << out;
  EXPECT_TRUE(Has(out, "--exclude-recent-frames must be >= 0, got -3")) << out;
  EXPECT_EQ(Vpr(with({"--source", "r", "--exclude-recent-seconds", "-1"}), &out), 2) << out;
  EXPECT_TRUE(Has(out, "--exclude-recent-seconds must be in [0, 9e9)")) << out;
}

TEST_F(MatcherCliTest, SaysWhenNoMatcherAnswers) {
  std::string out;
  const std::string domain = std::to_string(domain_);
  EXPECT_EQ(Vpr({"status", "--domain", domain, "--timeout-ms", "300"}, &out), 1) << out;
  EXPECT_TRUE(Has(out, "no matcher status received within 300 ms on domain " + domain)) << out;
  EXPECT_EQ(Vpr({"save", "--domain", domain, "--timeout-ms", "400"}, &out), 1) << out;
  EXPECT_TRUE(Has(out, "no matcher answered within 400 ms on domain " + domain + " (is vpr-matcher running")) << out;

  // vpr enrol with no matcher: every reference unconfirmed (never sent), listed, exit 1.
  std::mt19937 rng(34);
  DescriptorSet refs{vocabulary_.id, "global", 32, 8, {"a.jpg", "b.jpg", "c.jpg"}, {}, "", {}};
  for (int i = 0; i < 3; ++i) refs.descriptors.push_back(RandomDescriptor(32, 8, 4, rng));
  WriteDescriptorSet(dir_.File("none.vdesc"), refs);
  EXPECT_EQ(Vpr({"enrol", "--descriptors", dir_.File("none.vdesc"), "--domain", domain, "--timeout-ms", "400"}, &out), 1)
      << out;
  EXPECT_TRUE(Has(out, "no matcher answered within 400 ms on domain " + domain)) << out;
  EXPECT_TRUE(Has(out, "enrolled 0 of 3 references as source 'none'\n"
                       "  none enrolments: stored 0 (duplicates already stored 0), rejected 0, unconfirmed 3, failed 0\n"
                       "  unconfirmed 3: never sent: no matcher answered the handshake within 400 ms (--timeout-ms)\n"
                       "  not stored or answered: 3 of 3 frames:\n"
                       "    none frame 0 (a.jpg): unconfirmed\n"
                       "    none frame 1 (b.jpg): unconfirmed\n"
                       "    none frame 2 (c.jpg): unconfirmed\n"))
      << out;
}

}  // namespace
}  // namespace vpr::matcher_testing
