// Synthetic data for the matcher's tests: a vocabulary file of chosen shape, random sparse
// descriptors, and the top-k a query should get, computed offline with vpr::Score (independently of
// the database's search code).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "testing/dds_domain.h"
#include "db/db_test_support.h"
#include "db/reference_database.h"
#include "io/vocabulary_file.h"
#include "vlad/vlad_descriptor.h"
#include "vlad/vocabulary.h"

namespace vpr::matcher_testing {

struct TestVocabulary {
  std::string path;
  std::string id;
  int V = 0;
  int K = 0;
};

// A vocabulary of random centroids written to `path` (its id is the file's CRC, so another seed gives
// another id).
inline TestVocabulary WriteTestVocabulary(const std::string& path, int V, int K, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::vector<float> centroids(static_cast<size_t>(V) * K);
  for (float& c : centroids) c = normal(rng);
  Vocabulary vocabulary(VocabularyInfo{"synthetic", "none", 4, 1.f}, V, K, std::move(centroids));
  WriteVocabulary(path, vocabulary);
  return {path, vocabulary.id(), V, K};
}

// `n_words` distinct random words with Gaussian values, scaled to unit L2 norm (like a globally
// normalised Region-VLAD descriptor).
inline VladDescriptor RandomDescriptor(int V, int K, int n_words, std::mt19937& rng) {
  VladDescriptor d = vpr::testing::RandomDescriptor(rng, V, K, n_words);  // tests/common/db
  double sq = 0;
  for (float v : d.values) sq += double{v} * v;
  for (float& v : d.values) v = static_cast<float>(v / std::sqrt(sq));
  return d;
}

// `base` with Gaussian noise of deviation `sigma` added to its values (same words): a query of the
// place `base` was enrolled for.
inline VladDescriptor Perturbed(const VladDescriptor& base, float sigma, std::mt19937& rng) {
  VladDescriptor d = base;
  std::normal_distribution<float> normal(0.f, sigma);
  for (float& v : d.values) v += normal(rng);
  return d;
}

struct ExpectedMatch {
  ReferenceId id = 0;
  float score = 0.f;
};

// Best `k` references by vpr::Score, ties to the lower id, among those `allowed` accepts.
inline std::vector<ExpectedMatch> ExpectedTopK(const VladDescriptor& query,
                                               const std::map<ReferenceId, VladDescriptor>& references, int k,
                                               const std::function<bool(ReferenceId)>& allowed = {}) {
  std::vector<ExpectedMatch> all;
  for (const auto& [id, d] : references)
    if (!allowed || allowed(id)) all.push_back({id, Score(query, d)});
  std::sort(all.begin(), all.end(), [](const ExpectedMatch& a, const ExpectedMatch& b) {
    return a.score != b.score ? a.score > b.score : a.id < b.id;
  });
  if (all.size() > static_cast<size_t>(k)) all.resize(k);
  return all;
}

// CRC-32 (IEEE 802.3: reflected, polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF) bit by
// bit: an independent route to the partition rule (vpr::Crc32 uses zlib's table-driven code).
inline uint32_t BitwiseCrc32(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

// The shard that owns (source, frame) by the rule of docs/dds.md, "Sharding".
inline uint32_t ExpectedShard(const std::string& source, int64_t frame, uint32_t shard_count) {
  return BitwiseCrc32(source + "\n" + std::to_string(frame)) % shard_count;
}

// This test's own DDS domain (tests/common/testing/dds_domain.h).
inline int TestDomain() { return vpr::testing::ClaimTestDomain(); }

}  // namespace vpr::matcher_testing
