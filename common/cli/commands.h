// The subcommands of the `vpr` command line; each returns the process exit code.
#pragma once

namespace vpr::cli {

struct Command {
  const char* name;     // e.g. "vocab" (its own sub-verbs parse inside)
  const char* summary;  // one line for `vpr --help`
  int (*run)(int argc, char** argv);  // argv[0] is the command name
};

int RunModels(int argc, char** argv);
int RunVocab(int argc, char** argv);
int RunEncode(int argc, char** argv);
int RunEval(int argc, char** argv);
// DDS commands, talking to a running vpr-matcher (defined in matcher/client/cli_commands.cc).
int RunEnrol(int argc, char** argv);
int RunQuery(int argc, char** argv);
int RunStatus(int argc, char** argv);
int RunSave(int argc, char** argv);
int RunRemove(int argc, char** argv);

}  // namespace vpr::cli
