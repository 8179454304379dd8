// The subcommands of `vpr`. Each Add* function declares a subcommand of `vpr` (AddCommand: its own
// --help and --config), binds its flags to the fields of a settings struct, checks them when the
// command line is parsed (a usage error, exit 2), and registers what runs it (its exit code; a
// vpr::Error it throws is a run-time error, exit 1).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace vpr::cli {

struct Command {
  CLI::App* app;             // the subcommand (for vocab: vocab train, vocab info)
  std::function<int()> run;  // runs it once the command line is parsed
};
using Commands = std::vector<Command>;

// Offline commands (no DDS).
void AddModelsCommand(CLI::App& vpr, Commands& commands);
void AddVocabCommands(CLI::App& vpr, Commands& commands);
void AddEncodeCommand(CLI::App& vpr, Commands& commands);
void AddEvalCommand(CLI::App& vpr, Commands& commands);
// DDS commands, talking to a running vpr-matcher through the client library (matcher/client/).
void AddEnrolCommand(CLI::App& vpr, Commands& commands);
void AddQueryCommand(CLI::App& vpr, Commands& commands);
void AddStatusCommand(CLI::App& vpr, Commands& commands);
void AddSaveCommand(CLI::App& vpr, Commands& commands);
void AddRemoveCommand(CLI::App& vpr, Commands& commands);

}  // namespace vpr::cli
