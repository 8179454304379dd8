#include "cli/cli_support.h"

#include <filesystem>

#include "io/vocabulary_file.h"
#include "util/check.h"

namespace vpr::cli {

void EncoderSettings::Bind(CLI::App& app, bool vocab_required) {
  AddEncoderFlags(app, {&vocab, &model, &vlad, &workers, &max_pixels}, vocab_required);
}

LoadedVocabulary LoadVocabularyAndModel(const EncoderSettings& settings) {
  VPR_CHECK(!settings.vocab.empty(), "images are encoded here: give --vocab FILE");
  LoadedVocabulary out{ReadVocabulary(settings.vocab), {}};
  const std::string model = settings.model.empty() ? out.vocabulary.info().model_id : settings.model;
  out.spec = FindModelSpec(model);
  VPR_CHECK(out.spec.name == out.vocabulary.info().model_id, "vocabulary ", out.vocabulary.id(),
            " was learned for model '", out.vocabulary.info().model_id, "' but --model gives '", out.spec.name, "'");
  return out;
}

TraverseOptions TraverseOptionsOf(const EncoderSettings& settings, const std::string& label) {
  TraverseOptions o;
  o.threads = settings.workers;
  o.max_pixels = settings.max_pixels;
  o.label = label;
  return o;
}

std::string BaseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace vpr::cli
