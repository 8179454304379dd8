// Command-line flags (common/util/flags.h).
#include "util/flags.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

// Flags from a list of words; argv[0] is the program, parsing starts at `first`.
Flags Parse(std::vector<std::string> words, std::set<std::string> boolean = {}, int first = 1) {
  static std::vector<std::string> storage;
  storage = std::move(words);
  std::vector<char*> argv;
  for (auto& w : storage) argv.push_back(w.data());
  return Flags(static_cast<int>(argv.size()), argv.data(), first, std::move(boolean));
}

TEST(Flags, ValuesBooleansAndPositionals) {
  const Flags f = Parse({"vpr", "eval", "--vocab", "v.vocab", "--tolerance=2", "--quiet", "a.txt", "--power",
                         "0.25"},
                        {"quiet"});
  EXPECT_EQ(f.Required("vocab"), "v.vocab");
  EXPECT_EQ(f.Int("tolerance", 0), 2);
  EXPECT_TRUE(f.Bool("quiet"));
  EXPECT_FALSE(f.Bool("verbose"));
  EXPECT_EQ(f.Double("power", 0.5), 0.25);
  EXPECT_EQ(f.Double("scale", 1.5), 1.5);  // fallback
  EXPECT_EQ(f.String("norm", "global"), "global");
  EXPECT_EQ(f.positional(), (std::vector<std::string>{"eval", "a.txt"}));
}

TEST(Flags, RepeatedFlag) {
  const Flags f = Parse({"vpr", "--images", "a", "--images=b", "--images", "c"});
  EXPECT_EQ(f.All("images"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(f.All("other").empty());
}

TEST(Flags, StartsAtFirst) {
  const Flags f = Parse({"vpr", "vocab", "train", "--out", "o"}, {}, 3);
  EXPECT_TRUE(f.positional().empty());
  EXPECT_EQ(f.Required("out"), "o");
}

TEST(Flags, Errors) {
  EXPECT_VPR_ERROR(Parse({"vpr", "--vocab"}), "--vocab", "needs a value");
  const Flags f = Parse({"vpr", "--n", "12x", "--q", "one", "--typo", "1"});
  EXPECT_VPR_ERROR(f.Int("n", 0), "--n", "'12x'", "integer");
  EXPECT_VPR_ERROR(f.Double("q", 0), "--q", "'one'", "number");
  EXPECT_VPR_ERROR(f.Required("vocab"), "--vocab");
  EXPECT_VPR_ERROR(f.AllowOnly({"n", "q"}), "unknown flag --typo");
  EXPECT_NO_THROW(f.AllowOnly({"n", "q", "typo"}));
  const Flags big = Parse({"vpr", "--n", "99999999999"});
  EXPECT_VPR_ERROR(big.Int("n", 0), "'99999999999'");
}

}  // namespace
}  // namespace vpr
