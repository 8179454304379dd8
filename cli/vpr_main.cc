// `vpr`: one binary, one subcommand per task (see --help). Exit code 0 on success, 1 on an error, 2
// on bad usage (util/command_line.h).
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "util/command_line.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Region-VLAD visual place recognition: models, vocabularies, descriptors, evaluation, and the "
      "commands of a running vpr-matcher.\nEnvironment: VPR_SHARED_DIR (data and models, default "
      "../shared), VPR_MODEL_SPECS (model spec folder), VPR_DDS_PROFILES (Fast DDS profiles).",
      "vpr"};
  vpr::SetUpCommandLine(app);
  app.require_subcommand(1);
  vpr::cli::Commands commands;
  vpr::cli::AddModelsCommand(app, commands);
  vpr::cli::AddVocabCommands(app, commands);
  vpr::cli::AddEncodeCommand(app, commands);
  vpr::cli::AddEvalCommand(app, commands);
  vpr::cli::AddEnrolCommand(app, commands);
  vpr::cli::AddQueryCommand(app, commands);
  vpr::cli::AddStatusCommand(app, commands);
  vpr::cli::AddSaveCommand(app, commands);
  vpr::cli::AddRemoveCommand(app, commands);
  if (const std::optional<int> exit = vpr::ParseCommandLine(app, argc, argv)) return *exit;
  for (const vpr::cli::Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: error: %s\n", vpr::SelectedCommandName(app).c_str(), e.what());
      return vpr::kExitError;
    }
  }
  std::fprintf(stderr, "vpr: error: no command ran\n");  // require_subcommand makes this unreachable
  return vpr::kExitUsage;
}
