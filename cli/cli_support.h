// Pieces shared by the `vpr` subcommands: the encoder settings of the commands that encode images,
// the model a vocabulary was learned for, and the traverse encoding options.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "cnn/model_spec.h"
#include "io/image_decode.h"
#include "pipeline/encoder_flags.h"
#include "pipeline/place_encoder.h"
#include "pipeline/traverse_encoder.h"
#include "vlad/vocabulary.h"

namespace vpr::cli {

// What --vocab, --model, --norm, --power, --workers and --max-pixels say (pipeline/encoder_flags.h binds them).
struct EncoderSettings {
  std::string vocab;  // --vocab FILE: the vocabulary; it records the model, blob, N and q
  std::string model;  // --model NAME|PATH: model spec; empty = the vocabulary's model
  VladOptions vlad;   // --norm, --power
  int workers = 0;    // --workers: encoding workers, one network each; 0 = one per core
  uint64_t max_pixels = kDefaultMaxPixels;  // --max-pixels: larger images are refused before decoding

  void Bind(CLI::App& app, bool vocab_required);
};

// The vocabulary of `settings.vocab` and its model's spec (--model, default: the one the vocabulary
// records). Throws when the model spec's name differs from the vocabulary's, or without --vocab.
struct LoadedVocabulary {
  Vocabulary vocabulary;
  ModelSpec spec;
};
LoadedVocabulary LoadVocabularyAndModel(const EncoderSettings& settings);

// --workers, --max-pixels, and the progress label.
TraverseOptions TraverseOptionsOf(const EncoderSettings& settings, const std::string& label);

// File name without folders, for reports.
std::string BaseName(const std::string& path);

}  // namespace vpr::cli
