// `vpr`: one binary, one subcommand per task (see --help). Exit code 0 on success, 1 on error, 2 on
// bad usage.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "util/check.h"

namespace {

const vpr::cli::Command kCommands[] = {
    {"models", "list the model specs and whether their files are present", vpr::cli::RunModels},
    {"vocab", "train a vocabulary (vocab train) or describe one (vocab info)", vpr::cli::RunVocab},
    {"encode", "compute the descriptors of an image folder into a descriptor file", vpr::cli::RunEncode},
    {"eval", "match a query traverse against a reference traverse; AUC-PR, Recall@k, plots", vpr::cli::RunEval},
    {"enrol", "enrol images or descriptors as references of a running vpr-matcher", vpr::cli::RunEnrol},
    {"query", "ask a running vpr-matcher for the best references of images or descriptors", vpr::cli::RunQuery},
    {"status", "print the latest status of a running vpr-matcher", vpr::cli::RunStatus},
    {"save", "ask a running vpr-matcher to write its database file", vpr::cli::RunSave},
    {"remove", "remove references (by id, or all of a source) from a running vpr-matcher", vpr::cli::RunRemove},
};

void PrintUsage() {
  std::printf("usage: vpr COMMAND [flags]   (vpr COMMAND --help for its flags)\n\ncommands:\n");
  for (const auto& c : kCommands) std::printf("  %-8s %s\n", c.name, c.summary);
  std::printf("\nenvironment: VPR_SHARED_DIR (data and models, default ../shared), VPR_MODEL_SPECS (spec folder)\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    PrintUsage();
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vpr %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "vpr: unknown command '%s'\n\n", argv[1]);
  PrintUsage();
  return 2;
}
