// The command lines of `vpr`, vpr-matcher and vpr-extractor, run as the real executables: a table of
// bad usages (exit 2, one line naming the flag, key, file or value, then "run with --help for
// usage", never the usage itself), --help in every subcommand (exit 0, nothing run: a DDS command
// given --timeout-ms 60000 would wait that long for a matcher), --version everywhere, validation
// before any work, and run-time errors (exit 1).
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/child_process.h"
#include "testing/test_support.h"
#include "util/build_info.h"

#if !defined(VPR_CLI_EXE) || !defined(VPR_MATCHER_EXE) || !defined(VPR_EXTRACTOR_EXE)
#error "VPR_CLI_EXE, VPR_MATCHER_EXE and VPR_EXTRACTOR_EXE must be defined by the build"
#endif

namespace vpr {
namespace {

using vpr::testing::ChildProcess;
using Millis = std::chrono::milliseconds;

// Far above what a run that only parses its command line takes, far below a DDS wait of 60 s.
constexpr Millis kParseOnly{30000};

struct RunResult {
  std::optional<int> code;
  std::string output;
};

RunResult Start(const std::string& exe, const std::vector<std::string>& args) {
  ChildProcess p(exe, args);
  RunResult r;
  r.code = p.WaitExit(kParseOnly);
  r.output = p.Output();
  return r;
}

std::string Describe(const std::string& exe, const std::vector<std::string>& args) {
  std::string s = std::filesystem::path(exe).filename().string();
  for (const std::string& a : args) s += " " + a;
  return s;
}

class CommandLineUsage : public ::testing::Test {
 protected:
  void SetUp() override {
    vocab_ = dir_.Write("v.vocab", "not a vocabulary: only its existence is checked while parsing");
    images_ = dir_.File("images");
    std::filesystem::create_directories(images_);
    descriptors_ = dir_.Write("q.vdesc", "not read while parsing");
  }
  // `vpr eval` of two descriptor files with `extra` flags.
  std::vector<std::string> Eval(const std::vector<std::string>& extra) const {
    std::vector<std::string> args{"eval",        "--queries", descriptors_, "--references", descriptors_,
                                  "--tolerance", "2",         "--out",      dir_.File("e")};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  vpr::testing::TempDir dir_;
  std::string vocab_, images_, descriptors_;
};

TEST_F(CommandLineUsage, BadUsageIsOneLineNamingTheProblemAndExitsTwo) {
  const std::string typo_config = dir_.Write("typo.toml", "vocab = \"" + vocab_ + "\"\ndomian = 3\n");
  struct Case {
    std::string exe;
    std::vector<std::string> args;
    std::string error;  // the whole first line after "PROGRAM: error: "
    std::string program;
  };
  const std::vector<Case> cases = {
      {VPR_MATCHER_EXE,
       {"--vocab", vocab_, "--half-precison"},
       "unknown option --half-precison (did you mean --half-precision?)",
       "vpr-matcher"},
      // The typo does not take the next flag as its value: --vocab is still read (no "missing --vocab").
      {VPR_MATCHER_EXE,
       {"--half-precison", "--vocab", vocab_},
       "unknown option --half-precison (did you mean --half-precision?)",
       "vpr-matcher"},
      {VPR_MATCHER_EXE, {"--vocab", vocab_, "--domain", "250"}, "--domain: 250 is outside 0..232", "vpr-matcher"},
      {VPR_MATCHER_EXE, {"--domain", "3"}, "missing required flag --vocab", "vpr-matcher"},
      {VPR_MATCHER_EXE,
       {"--config", typo_config},
       "config file '" + typo_config + "': key 'domian' is not a flag of vpr-matcher (did you mean 'domain'?)",
       "vpr-matcher"},
      {VPR_EXTRACTOR_EXE,
       {"--vocab", vocab_, "--images", images_, "--exit-when-don"},
       "unknown option --exit-when-don (did you mean --exit-when-done?)",
       "vpr-extractor"},
      {VPR_EXTRACTOR_EXE,
       {"--vocab", vocab_, "--images", images_, "--domain", "250"},
       "--domain: 250 is outside 0..232",
       "vpr-extractor"},
      {VPR_EXTRACTOR_EXE,
       {"--vocab", vocab_, "--source", "s", "--images", images_},
       "--source s comes before any input; put it after the --images/--video/--camera-device/--dds-camera/--dds-topic it tags",
       "vpr-extractor"},
      {VPR_CLI_EXE, {}, "give a command: models, vocab, encode, eval, enrol, query, status, save, remove", "vpr"},
      {VPR_CLI_EXE, {"staus"}, "unknown command 'staus' (did you mean 'status'?)", "vpr"},
      {VPR_CLI_EXE, {"vocab"}, "give a command: train, info", "vpr vocab"},
      {VPR_CLI_EXE, {"vocab", "info"}, "missing FILE", "vpr vocab info"},
      {VPR_CLI_EXE,
       {"vocab", "info", dir_.File("none.vocab")},
       "FILE: file '" + dir_.File("none.vocab") + "' not found",
       "vpr vocab info"},
      // Checked before the vocabulary is read or any image encoded.
      {VPR_CLI_EXE,
       {"encode", "--vocab", vocab_, "--images", images_, "--out", "/nonexistent/dir/x.vdesc"},
       "--out: folder '/nonexistent/dir' does not exist",
       "vpr encode"},
      {VPR_CLI_EXE,
       {"encode", "--vocab", vocab_, "--images", images_, "--out", "x.vdesc", "--norm", "l2"},
       "--norm: 'l2' is not one of global, intra",
       "vpr encode"},
      {VPR_CLI_EXE,
       {"eval", "--queries", descriptors_, "--references", descriptors_, "--out", dir_.File("e")},
       "give exactly one of --tolerance and --ground-truth",
       "vpr eval"},
      // vpr eval's decision flags: refused while parsing, before a descriptor file is read.
      {VPR_CLI_EXE, Eval({"--rerank", "-1"}), "--rerank: -1 is outside 0..100000", "vpr eval"},
      {VPR_CLI_EXE, Eval({"--rerank-weight", "-2"}), "--rerank-weight must be >= 0, got -2", "vpr eval"},
      {VPR_CLI_EXE, Eval({"--rerank-tolerance", "2x"}), "--rerank-tolerance: '2x' is not a number", "vpr eval"},
      {VPR_CLI_EXE,
       Eval({"--sequence-speeds", "1:x"}),
       "--sequence-speeds: speeds '1:x': 'x' is not a number (expected MIN:MAX or MIN:MAX:STEP)",
       "vpr eval"},
      {VPR_CLI_EXE, Eval({"--precision", "1.5"}), "--precision must be in [0, 1], got 1.5", "vpr eval"},
      {VPR_CLI_EXE,
       Eval({"--open-set=5"}),
       "--open-set '5': expected A:B, reference indices (the range [A, B) is left out)",
       "vpr eval"},
      {VPR_CLI_EXE,
       Eval({"--montage-on", "cosine"}),
       "--montage-on, --query-images and --reference-images go with --montage N",
       "vpr eval"},
      {VPR_CLI_EXE,
       Eval({"--montage", "2", "--montage-on", "best"}),
       "--montage-on: unknown decision variable 'best' (known: cosine, reranked, margin, sequence, sequence-margin)",
       "vpr eval"},
      // --security: a folder or "none", in every program that talks DDS.
      {VPR_MATCHER_EXE,
       {"--vocab", vocab_, "--security", dir_.File("no-credentials")},
       "--security: DDS-Security folder '" + dir_.File("no-credentials") +
           "' is not a folder; create one with deploy/security/make_credentials.sh (or 'none': unsecured)",
       "vpr-matcher"},
      {VPR_CLI_EXE,
       {"query", "--descriptors", descriptors_, "--domain", "250"},
       "--domain: 250 is outside 0..232",
       "vpr query"},
      {VPR_CLI_EXE,
       {"query", "--descriptors", descriptors_, "--top-kk", "3"},
       "unknown option --top-kk (did you mean --top-k?)",
       "vpr query"},
      {VPR_CLI_EXE, {"status", "--timeout-ms", "0"}, "--timeout-ms: 0 is outside 1..3600000", "vpr status"},
      {VPR_CLI_EXE,
       {"remove", "--id", "12x"},
       "--id '12x' is not a reference id (a decimal number above 0)",
       "vpr remove"},
  };
  for (const Case& c : cases) {
    const RunResult r = Start(c.exe, c.args);
    const std::string what = Describe(c.exe, c.args);
    EXPECT_EQ(r.code, std::optional<int>(2)) << what << "\n" << r.output;
    EXPECT_EQ(r.output, c.program + ": error: " + c.error + "\nrun with --help for usage\n") << what;
  }
}

TEST_F(CommandLineUsage, DeprecatedNamesWarnAndStillWork) {
  // `vpr query --k` is `--top-k`: the same check applies to it (0 is refused) after the warning.
  const RunResult r = Start(VPR_CLI_EXE, {"query", "--descriptors", descriptors_, "--k", "0"});
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
  EXPECT_NE(r.output.find(" vpr warn: --k is deprecated and will be removed: use --top-k\n"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("vpr query: error: --top-k must be at least 1, got 0\n"), std::string::npos) << r.output;
  const RunResult t =
      Start(VPR_CLI_EXE, {"encode", "--vocab", vocab_, "--images", images_, "--out", "x", "--threads", "x"});
  EXPECT_EQ(t.code, std::optional<int>(2)) << t.output;
  EXPECT_NE(t.output.find("--threads: 'x' is not an integer"), std::string::npos) << t.output;
}

TEST_F(CommandLineUsage, HelpWorksEverywhereAndRunsNothing) {
  const std::vector<std::vector<std::string>> commands = {{"models"}, {"vocab"}, {"vocab", "train"}, {"vocab", "info"},
                                                          {"encode"}, {"eval"},  {"enrol"},          {"query"},
                                                          {"status"}, {"save"},  {"remove"}};
  for (size_t i = 0; i < commands.size(); ++i) {
    std::vector<std::string> args = commands[i];
    args.push_back(i % 2 == 0 ? "-h" : "--help");        // both names, alternately
    args.insert(args.end(), {"--timeout-ms", "60000"});  // DDS commands: would wait this long for a matcher
    const RunResult r = Start(VPR_CLI_EXE, args);
    std::string name = "vpr";
    for (const std::string& c : commands[i]) name += " " + c;
    EXPECT_EQ(r.code, std::optional<int>(0)) << Describe(VPR_CLI_EXE, args) << "\n" << r.output;
    EXPECT_NE(r.output.find("Usage: " + name + " [OPTIONS]"), std::string::npos) << r.output;
  }
  const RunResult matcher = Start(VPR_MATCHER_EXE, {"--help"});
  EXPECT_EQ(matcher.code, std::optional<int>(0));
  // Defaults come from MatcherOptions, next to each flag.
  EXPECT_NE(matcher.output.find("matches per query when the query asks for 0 (default 10)"), std::string::npos)
      << matcher.output;
  EXPECT_NE(matcher.output.find("--domain N"), std::string::npos) << matcher.output;
  const RunResult extractor = Start(VPR_EXTRACTOR_EXE, {"-h"});
  EXPECT_EQ(extractor.code, std::optional<int>(0));
  EXPECT_NE(extractor.output.find("Inputs (repeatable, in order):"), std::string::npos) << extractor.output;
  EXPECT_NE(extractor.output.find("frames waiting for a worker, at most (default 16)"), std::string::npos)
      << extractor.output;
}

TEST_F(CommandLineUsage, VersionEverywhere) {
  for (const auto& [exe, args, program] : std::vector<std::tuple<std::string, std::vector<std::string>, std::string>>{
           {VPR_CLI_EXE, {"--version"}, "vpr"},
           {VPR_CLI_EXE, {"status", "--version"}, "vpr"},
           {VPR_MATCHER_EXE, {"--version"}, "vpr-matcher"},
           {VPR_EXTRACTOR_EXE, {"--version"}, "vpr-extractor"}}) {
    const RunResult r = Start(exe, args);
    EXPECT_EQ(r.code, std::optional<int>(0)) << Describe(exe, args);
    EXPECT_EQ(r.output, VersionLine(program) + "\n") << Describe(exe, args);
  }
}

TEST_F(CommandLineUsage, RunTimeErrorsExitOne) {
  const RunResult r = Start(VPR_CLI_EXE, {"vocab", "info", vocab_});
  EXPECT_EQ(r.code, std::optional<int>(1)) << r.output;
  EXPECT_EQ(r.output.rfind("vpr vocab info: error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find(vocab_), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vpr
