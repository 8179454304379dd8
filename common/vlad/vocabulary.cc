#include "vlad/vocabulary.h"

#include <cmath>
#include <sstream>

#include "util/check.h"
#include "vlad/nearest_word.h"

namespace vpr {

std::string VocabularyInfo::ToString() const {
  std::ostringstream os;
  os << "model '" << model_id << "', blob '" << blob << "', N=" << top_n << ", q=" << step;
  return os.str();
}

Vocabulary::Vocabulary(VocabularyInfo info, int V, int K, std::vector<float> centroids)
    : info_(std::move(info)), V_(V), K_(K), centroids_(std::move(centroids)) {
  VPR_CHECK(V > 0 && K > 0, "vocabulary: V and K must be positive, got V=", V, " K=", K);
  VPR_CHECK(centroids_.size() == static_cast<size_t>(V) * K, "vocabulary: ", centroids_.size(),
            " centroid values for V=", V, " K=", K, " (expected V*K)");
  for (float x : centroids_) VPR_CHECK(std::isfinite(x), "vocabulary: a centroid holds a non-finite value");
  sq_norms_ = SquaredNorms(centroids_.data(), V, K);
}

std::vector<int32_t> Vocabulary::Assign(const float* features, int n) const {
  return NearestWords(centroids_.data(), sq_norms_, V_, K_, features, n);
}

void Vocabulary::CheckCompatible(const VocabularyInfo& features_info, int K) const {
  VPR_CHECK(K == K_, "vocabulary ", id_, " has K=", K_, " but the features have K=", K, " (", features_info.ToString(),
            "); train or load a vocabulary for this model and blob");
  VPR_CHECK(features_info == info_, "vocabulary ", id_, " was learned for ", info_.ToString(),
            " but the features come from ", features_info.ToString(),
            "; train a vocabulary with these settings or change them to match");
}

}  // namespace vpr
