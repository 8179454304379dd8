// The encoder flags of every program that turns images into descriptors (vpr encode / eval / enrol /
// query / vocab train, vpr-extractor), bound once: --vocab FILE, --model NAME|PATH, --norm
// global|intra, --power G, --workers N, --max-pixels N. `--workers` counts pipeline workers that each own a copy of
// the network (the memory and the cores go with it); plain thread counts are called --threads (the
// matcher's query threads, --search-threads). `--threads` is kept as a deprecated alias here.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "vlad/vlad_encoder.h"

namespace vpr {

struct EncoderFlags {
  std::string* vocab = nullptr;  // --vocab FILE (nullptr: no such flag, e.g. vocab train)
  std::string* model = nullptr;  // --model NAME|PATH; empty = the vocabulary's model
  VladOptions* vlad = nullptr;   // --norm, --power (nullptr: none)
  int* workers = nullptr;        // --workers N, 0 = one per core
  uint64_t* max_pixels = nullptr;  // --max-pixels N: larger images are refused before decoding (nullptr: none)
};

// `vocab_required`: --vocab must be given (else it is needed only for images, checked later).
void AddEncoderFlags(CLI::App& app, const EncoderFlags& fields, bool vocab_required);

}  // namespace vpr
