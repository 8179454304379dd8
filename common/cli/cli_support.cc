#include "cli/cli_support.h"

#include <filesystem>

#include "io/vocabulary_file.h"
#include "util/check.h"

namespace vpr::cli {

const char* kEncoderFlagsHelp =
    "  --vocab FILE        vocabulary (it records the model, blob, N and q it was learned for)\n"
    "  --model NAME|PATH   model spec; default: the vocabulary's model\n"
    "  --norm global|intra VLAD normalisation (default global)\n"
    "  --power G           signed power normalisation exponent (default 0.5)\n"
    "  --threads T         worker threads, one network each (default: all cores)\n"
    "  --max-pixels N      an image whose header says more than N pixels is refused before decoding\n"
    "                      (default 50000000)\n";

LoadedVocabulary LoadVocabularyAndModel(const Flags& flags) {
  LoadedVocabulary out{ReadVocabulary(flags.Required("vocab")), {}};
  const std::string model = flags.String("model", out.vocabulary.info().model_id);
  out.spec = FindModelSpec(model);
  VPR_CHECK(out.spec.name == out.vocabulary.info().model_id, "vocabulary ", out.vocabulary.id(),
            " was learned for model '", out.vocabulary.info().model_id, "' but --model gives '", out.spec.name, "'");
  return out;
}

VladOptions VladOptionsFromFlags(const Flags& flags) {
  VladOptions o;
  o.normalization = ParseNormalization(flags.String("norm", ToString(o.normalization)));
  o.power = static_cast<float>(flags.Double("power", o.power));
  o.Check();
  return o;
}

TraverseOptions TraverseOptionsFromFlags(const Flags& flags, const std::string& label) {
  TraverseOptions o;
  o.threads = flags.Int("threads", o.threads);
  VPR_CHECK(o.threads >= 0, "--threads must be >= 0");
  const int max_pixels = flags.Int("max-pixels", static_cast<int>(o.max_pixels));
  VPR_CHECK(max_pixels >= 1, "--max-pixels must be at least 1, got ", max_pixels);
  o.max_pixels = static_cast<uint64_t>(max_pixels);
  o.label = label;
  return o;
}

std::string BaseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace vpr::cli
