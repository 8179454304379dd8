// The vocabulary file (format in docs/formats.md): versioned header with V, K, model id, blob, N and
// q, the centroids, and a CRC-32 over everything before it, which is also the vocabulary's id.
#pragma once

#include <string>

#include "vlad/vocabulary.h"

namespace vpr {

// Writes atomically (temp file + rename) and sets the vocabulary's id.
void WriteVocabulary(const std::string& path, Vocabulary& vocabulary);

// Throws vpr::Error naming the file for a missing, truncated, corrupt or foreign file.
Vocabulary ReadVocabulary(const std::string& path);

// Serialised forms, for tests and for carrying a vocabulary over the wire.
std::vector<uint8_t> SerializeVocabulary(const Vocabulary& vocabulary);
Vocabulary DeserializeVocabulary(const std::vector<uint8_t>& bytes, const std::string& what);

}  // namespace vpr
