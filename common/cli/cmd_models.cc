#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cnn/model_spec.h"
#include "util/flags.h"

namespace vpr::cli {

int RunModels(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr models\n  Lists the model specs in %s (VPR_MODEL_SPECS) and whether their files exist.\n",
                ModelSpecDir().c_str());
    return 0;
  }
  flags.AllowOnly({"help"});
  for (const ModelSpec& s : ListModelSpecs()) {
    const bool present = std::filesystem::exists(s.WeightsPath()) &&
                         (s.config.empty() || std::filesystem::exists(s.ConfigPath()));
    std::printf("%-28s %-5s %dx%d %-11s blob %-14s %s\n", s.name.c_str(), s.format.c_str(), s.input_width,
                s.input_height, s.resize == ResizeMode::kPlain ? "plain" : "center-crop", s.default_blob.c_str(),
                present ? "[files present]" : "[files missing]");
    if (!s.description.empty()) std::printf("    %s\n", s.description.c_str());
    std::string blobs;
    for (const auto& b : s.blobs) blobs += " " + b;
    std::printf("    blobs:%s\n    files: %s\n", blobs.c_str(), s.WeightsPath().c_str());
  }
  return 0;
}

}  // namespace vpr::cli
