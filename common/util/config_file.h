// The reader behind --config FILE: TOML (or INI) through CLI11's parser, one key per long flag,
//   vocab = "/etc/vpr/vocabulary.vocab"
//   half-precision = true
//   include-source = ["robot1", "robot2"]
// applied to the (sub)command selected on the command line; a flag given on the command line
// overrides its key. Stricter than CLI11, which would skip such keys silently: a key no flag has, a
// key given twice, several values for a one-value flag, a [section] or dotted key, or the keys help,
// version and config are errors (UsageError) naming the key and the file, with the closest flag
// name. A subcommand's file may also set the program's own flags (log-level), as its command line may.
#pragma once

#include <CLI/CLI.hpp>
#include <set>
#include <string>
#include <vector>

#include "util/command_line.h"

namespace vpr {

class ConfigFile : public CLI::ConfigTOML {
 public:
  explicit ConfigFile(const CLI::App* root) : root_(root) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;

  // Keys kept aside, in file order, instead of being applied (ValuesInOrder reads them).
  void KeepInOrder(const std::vector<std::string>& names) { ordered_.insert(names.begin(), names.end()); }
  const std::vector<GivenValue>& kept() const { return kept_; }

 private:
  std::string FileName() const;

  const CLI::App* root_;
  std::set<std::string> ordered_;
  mutable std::vector<GivenValue> kept_;
};

}  // namespace vpr
