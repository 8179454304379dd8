// The command line of every vpr executable (the services, `vpr`, the benchmarks, test helpers), on
// CLI11 (Debian libcli11-dev, header-only): flags bind to the fields of an options struct, so the
// defaults live in one place and --help shows them. What every executable shares:
// - -h/--help (also in every subcommand; nothing runs), --version (VersionLine), --log-level,
//   --config FILE (TOML/INI, config_file.h: keys named like the long flags; flags override the file);
// - "--name value" and "--name=value"; a switch also takes "--name=true|false";
// - an unknown flag is never mistaken for a value or swallows the next argument: it is reported after
//   parsing with the closest known name ("unknown option --half-precison (did you mean
//   --half-precision?)");
// - usage errors (bad flags, values, config files, Options::Check) exit 2 with one line and "run with
//   --help for usage", run-time errors exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "util/check.h"
#include "util/log.h"

namespace vpr {

constexpr int kExitError = 1;  // a run-time failure: unreadable data, no matcher, a refused request
constexpr int kExitUsage = 2;  // a bad command line or config file

// A command line or config file that is wrong; the message names the flag, key, file or value.
class UsageError : public Error {
 public:
  using Error::Error;
};

// Makes `app` (a program's root) a vpr command line as above, and names ProcessLog() after it.
void SetUpCommandLine(CLI::App& app);

// A subcommand of `parent` set up the same way, with its own --config FILE (keys: its long flags).
CLI::App* AddCommand(CLI::App& parent, const std::string& name, const std::string& description);

// More about a subcommand, under its one-line description in its own --help (the program's list of
// commands shows the one line only).
void Explain(CLI::App* command, const std::string& text);

// Parses `args` (without the program name). Throws UsageError (one line naming what is wrong), or
// lets CLI11's CallForHelp / CallForAllHelp / CallForVersion through.
void ParseArgs(CLI::App& app, std::vector<std::string> args);

// main's form: nullopt to go on; else the exit code once printed: help or version 0 (stdout), a
// usage error kExitUsage ("PROGRAM: error: MESSAGE" + "run with --help for usage" on stderr).
std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv);

// A whole main for programs without subcommands (benchmarks, test helpers): parses as above, then
// returns run()'s exit code; an exception from run() is "PROGRAM: error: WHAT" on stderr, exit 1.
int RunMain(CLI::App& app, int argc, char** argv, const std::function<int()>& run);

// "vpr query": the program and the subcommands selected on its command line.
std::string SelectedCommandName(const CLI::App& app);

// Flags whose meaning depends on their neighbours (vpr-extractor's inputs and the --source / --role
// after each): their values in the order given, from the command line when it names any of them,
// else from the config file, in file order. `names` are long names without "--"; KeepInOrder must
// name them before parsing (the config file keeps them aside instead of applying them).
struct GivenValue {
  std::string name;   // "images"
  std::string value;  // "/data/day_left"
};
void KeepInOrder(CLI::App& app, const std::vector<std::string>& names);
std::vector<GivenValue> ValuesInOrder(const CLI::App& app, const std::vector<std::string>& names);

// Marks a deprecated flag name: hidden from --help (its group, kDeprecatedGroup, is not listed), not
// suggested, writes the same field, and warns on use.
inline constexpr const char* kDeprecatedGroup = "Deprecated";
void Deprecate(CLI::Option* alias, const std::string& current);

}  // namespace vpr
