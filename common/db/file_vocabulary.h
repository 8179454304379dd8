// The check every database file (snapshot, journal) makes before its contents are used: it holds
// descriptors of the vocabulary in use, with that vocabulary's shape.
#pragma once

#include <string>

namespace vpr {

// Throws vpr::Error starting with `what` (the file) unless the file's vocabulary id and shape are the
// ones in use. A shape that differs is named first (V: another vocabulary size; K: features of
// another network layer or model), with both ids; otherwise the two ids.
void CheckFileVocabulary(const std::string& what, const std::string& file_id, int file_V, int file_K,
                         const std::string& vocabulary_id, int V, int K);

}  // namespace vpr
