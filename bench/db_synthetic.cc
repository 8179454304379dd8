#include "db_synthetic.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "util/check.h"

namespace vpr::bench {

namespace {

// splitmix64: a fast, well-mixed stream per (seed, index), so any descriptor is regenerated alone.
struct Random {
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace

WordStatistics MeasureWordStatistics(const std::vector<VladDescriptor>& descriptors, const std::string& origin) {
  VPR_CHECK(!descriptors.empty(), "word statistics: no descriptors");
  WordStatistics s;
  s.origin = origin;
  s.popularity.assign(descriptors[0].V, 0.0);
  for (const VladDescriptor& d : descriptors) {
    if (d.words.empty()) continue;
    s.word_counts.push_back(static_cast<int>(d.words.size()));
    for (WordId u : d.words) s.popularity[u] += 1.0 / static_cast<double>(descriptors.size());
  }
  VPR_CHECK(!s.word_counts.empty(), "word statistics: every descriptor is empty");
  return s;
}

WordStatistics UniformWordStatistics(int V, int words) {
  WordStatistics s;
  s.word_counts = {words};
  s.popularity.assign(V, static_cast<double>(words) / V);
  s.origin = "uniform, " + std::to_string(words) + " of " + std::to_string(V) + " words";
  return s;
}

SyntheticDescriptors::SyntheticDescriptors(WordStatistics statistics, int V, int K, uint64_t seed)
    : statistics_(std::move(statistics)), V_(V), K_(K), seed_(seed) {
  VPR_CHECK(static_cast<int>(statistics_.popularity.size()) == V, "synthetic descriptors: popularity of ",
            statistics_.popularity.size(), " words for V=", V);
}

std::vector<WordId> SyntheticDescriptors::DrawWords(uint64_t stream) const {
  Random random{seed_ ^ (stream * 0x2545f4914f6cdd1dull)};
  const int n = statistics_.word_counts[random.Next() % statistics_.word_counts.size()];
  // Weighted sampling without replacement (Efraimidis-Spirakis): the n largest u^(1/w).
  std::vector<std::pair<double, WordId>> keys;
  keys.reserve(V_);
  for (int u = 0; u < V_; ++u) {
    const double w = std::max(statistics_.popularity[u], 1e-9);
    keys.emplace_back(std::log(std::max(random.Uniform(), 1e-300)) / w, static_cast<WordId>(u));
  }
  std::partial_sort(keys.begin(), keys.begin() + n, keys.end(), std::greater<>());
  std::vector<WordId> words(n);
  for (int i = 0; i < n; ++i) words[i] = keys[i].second;
  std::sort(words.begin(), words.end());
  return words;
}

VladDescriptor SyntheticDescriptors::Draw(uint64_t stream) const {
  VladDescriptor d;
  d.V = V_;
  d.K = K_;
  d.words = DrawWords(stream);
  Random random{~seed_ ^ (stream * 0x9e3779b97f4a7c15ull)};
  d.values.resize(d.words.size() * K_);
  double norm = 0.0;
  for (size_t i = 0; i < d.words.size(); ++i) {
    // Words carry unequal energy, as real residual sums do (more regions, larger residual).
    const double scale = 0.2 + random.Uniform();
    for (int k = 0; k < K_; ++k) {
      const double v = scale * (2.0 * random.Uniform() - 1.0);
      d.values[i * K_ + k] = static_cast<float>(v);
      norm += v * v;
    }
  }
  const float inv = static_cast<float>(1.0 / std::sqrt(norm));
  for (float& v : d.values) v *= inv;
  return d;
}

VladDescriptor SyntheticDescriptors::Reference(uint64_t index) const { return Draw(2 * index); }

std::vector<WordId> SyntheticDescriptors::ReferenceWords(uint64_t index) const { return DrawWords(2 * index); }

VladDescriptor SyntheticDescriptors::Query(uint64_t q, uint64_t near) const {
  VladDescriptor noise = Draw(2 * (q + (uint64_t{1} << 40)) + 1);
  if (q % 2 == 1) return noise;
  VladDescriptor d = Reference(near);
  // Same words, values moved by a noise of 30 % of the energy: one clear best match, the rest random.
  Random random{seed_ + q};
  double norm = 0.0;
  for (float& v : d.values) {
    v += static_cast<float>(0.3 * (2.0 * random.Uniform() - 1.0) / std::sqrt(static_cast<double>(d.values.size())));
    norm += static_cast<double>(v) * v;
  }
  const float inv = static_cast<float>(1.0 / std::sqrt(norm));
  for (float& v : d.values) v *= inv;
  return d;
}

}  // namespace vpr::bench
