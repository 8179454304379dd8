// `vocab FILE`: writes a random vocabulary (V=16, K=8). `run FILE DOMAIN`: enrols three unit-norm
// random descriptors into the vpr-matcher on DOMAIN and queries each; exit 0 when every query's best
// match is its own reference with score 1 (a unit vector dotted with itself).
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <vpr/client/matcher_client.h>
#include "io/vocabulary_file.h"
#include "vlad/vocabulary.h"

int main(int argc, char** argv) {
  const std::string mode = argc > 2 ? argv[1] : "";
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  if (mode == "vocab") {
    std::vector<float> centroids(16 * 8);
    for (float& c : centroids) c = normal(rng);
    vpr::Vocabulary vocabulary(vpr::VocabularyInfo{"synthetic", "none", 4, 1.f}, 16, 8, centroids);
    vpr::WriteVocabulary(argv[2], vocabulary);
    return 0;
  }
  if (mode != "run" || argc != 4) return std::fprintf(stderr, "usage: %s vocab FILE | run FILE DOMAIN\n", argv[0]), 2;
  vpr::client::ClientOptions options;
  options.dds.domain = std::stoi(argv[3]);
  options.vocabulary_id = vpr::ReadVocabulary(argv[2]).id();
  vpr::client::MatcherClient client(options);
  const vpr::client::Millis timeout(10000);
  int failures = 0;
  std::vector<std::pair<vpr::VladDescriptor, vpr::ReferenceId>> enrolled;
  for (int i = 0; i < 3; ++i) {
    vpr::VladDescriptor d;
    d.V = 16, d.K = 8, d.words = {i, i + 4, i + 9};
    double sq = 0;
    for (int j = 0; j < 3 * 8; ++j) d.values.push_back(normal(rng)), sq += d.values.back() * d.values.back();
    for (float& v : d.values) v = static_cast<float>(v / std::sqrt(sq));
    enrolled.emplace_back(d, client.Enrol(d, "external", i, 0, "", timeout));
  }
  for (const auto& [d, id] : enrolled) {
    const vpr::client::QueryAnswer answer = client.Query(d, vpr::client::QueryOptions{}, timeout);
    const bool ok = !answer.matches.empty() && answer.matches[0].reference_id == id &&
                    std::fabs(answer.matches[0].score - 1.f) < 1e-4f && answer.database_size == 3;
    std::printf("reference %llu: best %llu score %.5f database_size %llu %s\n", (unsigned long long)id,
                answer.matches.empty() ? 0ull : (unsigned long long)answer.matches[0].reference_id,
                answer.matches.empty() ? 0.f : answer.matches[0].score, (unsigned long long)answer.database_size,
                ok ? "ok" : "WRONG");
    failures += !ok;
  }
  return failures == 0 ? 0 : 1;
}
