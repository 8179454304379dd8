// Pieces shared by the `vpr` subcommands: the model a vocabulary was learned for, and encoder settings.
#pragma once

#include <string>

#include "cnn/model_spec.h"
#include "pipeline/place_encoder.h"
#include "pipeline/traverse_encoder.h"
#include "util/flags.h"
#include "vlad/vocabulary.h"

namespace vpr::cli {

// --vocab FILE, and --model (default: the model recorded in the vocabulary). Throws when the model
// spec's name differs from the vocabulary's.
struct LoadedVocabulary {
  Vocabulary vocabulary;
  ModelSpec spec;
};
LoadedVocabulary LoadVocabularyAndModel(const Flags& flags);

// --norm global|intra, --power.
VladOptions VladOptionsFromFlags(const Flags& flags);
// --threads, --max-pixels, and the progress label.
TraverseOptions TraverseOptionsFromFlags(const Flags& flags, const std::string& label);

// The encoder flags' help text, shared by encode and eval.
extern const char* kEncoderFlagsHelp;

// File name without folders, for reports.
std::string BaseName(const std::string& path);

}  // namespace vpr::cli
