// The command line every executable shares (common/util/command_line.h, config_file.h,
// flag_checks.h), on a small program of its own: switches with values, unknown flags named with a
// suggestion and never taking the next argument, reworded CLI11 errors, help and version, config
// files (keys, overrides, refusals), values kept in order, deprecated names.
#include "util/command_line.h"

#include <gtest/gtest.h>

#include "testing/command_line_testing.h"
#include "testing/test_support.h"
#include "util/flag_checks.h"
#include "util/build_info.h"

namespace vpr {
namespace {

using vpr::testing::ErrorMessage;

// A program with one flag of each kind and a subcommand.
struct Toy {
  std::string vocab;
  int domain = 0;
  bool half = false;
  std::vector<std::string> include;
  int top_k = 1;
  int timeout_ms = 5000;
  float threshold = 0.1f;
  CLI::App app{"toy program", "toy"};
  CLI::App* status = nullptr;

  Toy() {
    SetUpCommandLine(app);
    app.add_option("--vocab", vocab, "vocabulary")->type_name("FILE");
    app.add_option("--domain", domain, "domain")->type_name("N")->check(InRange(0, 232));
    app.add_flag("--half-precision", half, "half");
    app.add_option("--threshold", threshold, "threshold");
    app.add_option("--include-source", include, "sources")->allow_extra_args(false);
    CLI::Option* top = app.add_option("--top-k", top_k, "k");
    Deprecate(app.add_option("--k", top_k)->excludes(top), "--top-k");
    app.final_callback([this] { VPR_CHECK(top_k >= 1, "--top-k must be at least 1, got ", top_k); });
    status = AddCommand(app, "status", "status");
    status->add_option("--timeout-ms", timeout_ms, "timeout")->check(InRange(1, 100000));
  }
  void Parse(const std::vector<std::string>& args) { ParseArgs(app, args); }
  std::string Error(const std::vector<std::string>& args) {
    return vpr::testing::UsageErrorOf([&] { Parse(args); });
  }
};

TEST(CommandLine, SwitchesTakeTrueAndFalse) {
  for (const auto& [arg, expected] : std::vector<std::pair<std::string, bool>>{
           {"--half-precision", true}, {"--half-precision=true", true}, {"--half-precision=false", false}}) {
    Toy t;
    t.Parse({arg});
    EXPECT_EQ(t.half, expected) << arg;
  }
  Toy t;
  t.Parse({});
  EXPECT_FALSE(t.half);
}

TEST(CommandLine, ValuesBothWaysAndRepeatedLists) {
  Toy t;
  t.Parse({"--vocab", "v.vocab", "--domain=7", "--include-source", "a", "--include-source=b"});
  EXPECT_EQ(t.vocab, "v.vocab");
  EXPECT_EQ(t.domain, 7);
  EXPECT_EQ(t.include, (std::vector<std::string>{"a", "b"}));
}

TEST(CommandLine, AMisspeltFlagIsNamedWithASuggestionAndTakesNothing) {
  Toy t;
  EXPECT_EQ(t.Error({"--half-precison", "--vocab", "v"}),
            "unknown option --half-precison (did you mean --half-precision?)");
  EXPECT_EQ(t.vocab, "v");  // --vocab after the typo was still read as a flag, not as the typo's value
  EXPECT_EQ(Toy().Error({"--domian=3"}), "unknown option --domian (did you mean --domain?)");
  EXPECT_EQ(Toy().Error({"--verbose"}), "unknown option --verbose");
  EXPECT_EQ(Toy().Error({"stray"}), "unknown command 'stray'");
  EXPECT_EQ(Toy().Error({"staus"}), "unknown command 'staus' (did you mean 'status'?)");
  EXPECT_EQ(Toy().Error({"status", "extra"}), "unexpected argument 'extra'");
  // In a subcommand the suggestions are its flags (and the program's).
  EXPECT_EQ(Toy().Error({"status", "--timeout-sm", "5"}), "unknown option --timeout-sm (did you mean --timeout-ms?)");
}

TEST(CommandLine, ValueErrorsNameTheFlag) {
  EXPECT_EQ(Toy().Error({"--domain", "250"}), "--domain: 250 is outside 0..232");
  EXPECT_EQ(Toy().Error({"--domain", "x"}), "--domain: 'x' is not an integer (0..232)");
  EXPECT_EQ(Toy().Error({"--domain"}), "--domain needs a value");
  EXPECT_EQ(Toy().Error({"--threshold", "0.5x"}), "--threshold: '0.5x' is not a number");
  EXPECT_EQ(Toy().Error({"--top-k", "0"}), "--top-k must be at least 1, got 0");  // the options' Check
  EXPECT_NE(Toy().Error({"--domain", "1", "--domain", "2"}).find("--domain"), std::string::npos);
  EXPECT_EQ(Toy().Error({"--log-level", "loud"}).rfind("--log-level: ", 0), 0u);
}

TEST(CommandLine, HelpAndVersionComeFirstAndRunNothing) {
  Toy t;
  EXPECT_THROW(t.Parse({"status", "-h", "--timeout-ms", "0"}), CLI::CallForHelp);
  EXPECT_THROW(Toy().Parse({"--help", "--no-such-flag"}), CLI::CallForHelp);
  try {
    Toy().Parse({"status", "--version"});  // the program's --version works in a subcommand too
    ADD_FAILURE() << "no version";
  } catch (const CLI::CallForVersion& e) {
    EXPECT_EQ(std::string(e.what()), VersionLine("toy"));
  }
  const std::string help = Toy().app.help();
  EXPECT_NE(help.find("--domain N"), std::string::npos) << help;
  EXPECT_NE(help.find("domain (default 0)"), std::string::npos) << help;
  EXPECT_EQ(help.find("--k "), std::string::npos) << "a deprecated name is hidden:\n" << help;
}

TEST(CommandLine, DeprecatedNameWritesTheSameFieldAndWarns) {
  std::vector<std::string> lines;
  ProcessLog().SetSink([&](const LogRecord& r) { lines.push_back(r.message); });
  Toy t;
  t.Parse({"--k", "3"});
  ProcessLog().SetSink(nullptr);
  EXPECT_EQ(t.top_k, 3);
  EXPECT_EQ(lines, (std::vector<std::string>{"--k is deprecated and will be removed: use --top-k"}));
  EXPECT_NE(Toy().Error({"--k", "3", "--top-k", "4"}).find("excludes"), std::string::npos);
}

class ConfigFileTest : public ::testing::Test {
 protected:
  vpr::testing::TempDir dir_;
};

TEST_F(ConfigFileTest, KeysAreTheLongFlagsAndFlagsOverrideThem) {
  const std::string file = dir_.Write("toy.toml",
                                      "# comment\n"
                                      "vocab = \"/etc/v.vocab\"\n"
                                      "domain = 7\n"
                                      "half-precision = true\n"
                                      "include-source = [\"a\", \"b\"]\n"
                                      "log-level = \"warn\"\n");
  Toy t;
  t.Parse({"--config", file, "--domain", "9"});
  EXPECT_EQ(t.vocab, "/etc/v.vocab");
  EXPECT_EQ(t.domain, 9);  // the command line wins
  EXPECT_TRUE(t.half);
  EXPECT_EQ(t.include, (std::vector<std::string>{"a", "b"}));
  Toy u;
  u.Parse({"--half-precision=false", "--include-source", "c", "--config", file});
  EXPECT_FALSE(u.half);
  EXPECT_EQ(u.include, (std::vector<std::string>{"c"}));  // a list on the command line replaces the file's
  ProcessLog().SetLevel(LogLevel::kInfo);                 // log-level = "warn" set the process's level
}

TEST_F(ConfigFileTest, BadKeysAreErrorsNamingTheKeyAndTheFile) {
  const std::string typo = dir_.Write("typo.toml", "domian = 3\n");
  EXPECT_EQ(Toy().Error({"--config", typo}),
            "config file '" + typo + "': key 'domian' is not a flag of toy (did you mean 'domain'?)");
  const std::string twice = dir_.Write("twice.toml", "domain = 3\nvocab = \"v\"\ndomain = 4\n");
  EXPECT_EQ(Toy().Error({"--config", twice}), "config file '" + twice + "': key 'domain' is given twice");
  const std::string list = dir_.Write("list.toml", "domain = [1, 2]\n");
  EXPECT_EQ(Toy().Error({"--config", list}),
            "config file '" + list + "': key 'domain' takes one value, got 2 (a list, or the key repeated)");
  const std::string section = dir_.Write("section.toml", "[status]\ntimeout-ms = 3\n");
  EXPECT_EQ(Toy().Error({"--config", section}),
            "config file '" + section +
                "': [status]: sections and dotted keys are not used; give the keys at the top, named like the long "
                "flags");
  const std::string dotted = dir_.Write("dotted.toml", "status.timeout-ms = 3\n");
  EXPECT_NE(Toy().Error({"--config", dotted}).find("key 'status.timeout-ms': sections and dotted keys"),
            std::string::npos);
  const std::string range = dir_.Write("range.toml", "domain = 300\n");
  EXPECT_EQ(Toy().Error({"--config", range}), "--domain: 300 is outside 0..232");
  EXPECT_EQ(Toy().Error({"--config", dir_.File("missing.toml")}).rfind("--config: ", 0), 0u);
  const std::string help = dir_.Write("help.toml", "help = true\n");
  EXPECT_NE(Toy().Error({"--config", help}).find("key 'help' cannot be set in a config file"), std::string::npos);
}

TEST_F(ConfigFileTest, ASubcommandReadsItsOwnKeys) {
  const std::string file = dir_.Write("status.toml", "timeout-ms = 1234\nlog-level = \"info\"\n");
  Toy t;
  t.Parse({"status", "--config", file});
  EXPECT_EQ(t.timeout_ms, 1234);
  // The program's own flags too, as on the command line; any other key is refused.
  const std::string program = dir_.Write("program.toml", "domain = 3\n");
  Toy u;
  u.Parse({"status", "--config", program});
  EXPECT_EQ(u.domain, 3);
  const std::string wrong = dir_.Write("wrong.toml", "timeout = 3\n");
  EXPECT_EQ(Toy().Error({"status", "--config", wrong}),
            "config file '" + wrong + "': key 'timeout' is not a flag of toy status");
}

TEST_F(ConfigFileTest, OrderedValuesComeFromTheCommandLineOrElseTheFile) {
  auto make = [](std::vector<std::string>* a, std::vector<std::string>* b, CLI::App& app) {
    app.add_option("--a", *a)->allow_extra_args(false);
    app.add_option("--b", *b)->allow_extra_args(false);
    KeepInOrder(app, {"a", "b"});
  };
  const std::string file = dir_.Write("ordered.toml", "a = \"1\"\nb = \"x\"\ndomain = 5\na = \"2\"\nb = \"y\"\n");
  {
    Toy t;
    std::vector<std::string> a, b;
    make(&a, &b, t.app);
    t.Parse({"--config", file});
    const std::vector<GivenValue> v = ValuesInOrder(t.app, {"a", "b"});
    ASSERT_EQ(v.size(), 4u);
    EXPECT_EQ(v[0].name + v[0].value + v[1].name + v[1].value + v[2].name + v[2].value + v[3].name + v[3].value,
              "a1bxa2by");
    EXPECT_EQ(t.domain, 5);  // the other keys still apply
  }
  {
    Toy t;
    std::vector<std::string> a, b;
    make(&a, &b, t.app);
    t.Parse({"--b", "p", "--config", file, "--domain", "6", "--a=q", "--b", "r"});
    const std::vector<GivenValue> v = ValuesInOrder(t.app, {"a", "b"});  // the file's are ignored
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(v[0].name + v[0].value + v[1].name + v[1].value + v[2].name + v[2].value, "bpaqbr");
  }
}

TEST(FlagChecks, OutputPathsNeedTheirFolder) {
  vpr::testing::TempDir dir;
  std::string ok = dir.File("x.vdesc"), missing = "/nonexistent/dir/x", folder = dir.path();
  EXPECT_EQ(OutputFile()(ok), "");
  EXPECT_EQ(OutputFile()(missing), "folder '/nonexistent/dir' does not exist");
  EXPECT_EQ(OutputFile()(folder), "'" + folder + "' is a folder, not a file");
  std::string deep = dir.File("a/b/c"), under_file = dir.Write("f", "x") + "/sub";
  EXPECT_EQ(OutputFolder()(deep), "");  // made when written
  EXPECT_EQ(OutputFolder()(under_file),
            "'" + dir.File("f") + "' is not a folder, so '" + under_file + "' cannot be made");
  std::string absent = dir.File("absent");
  EXPECT_EQ(InputFile()(absent), "file '" + absent + "' not found");
  EXPECT_EQ(InputFolder()(absent), "folder '" + absent + "' not found");
  EXPECT_EQ(InputFolder()(folder), "");
}

}  // namespace
}  // namespace vpr
