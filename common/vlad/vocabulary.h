// The vocabulary of V regional words (the paper, section III-C): k-means centroids of regional
// features, plus what they were learned from, so that a vocabulary is never applied to the features
// of another network, layer or region setting.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

// What the regional features were made with; must match at encoding time.
struct VocabularyInfo {
  std::string model_id;  // model spec name, e.g. "squeezenet1.1_places365"
  std::string blob;      // feature blob, e.g. "fire6/concat"
  int top_n = 0;         // regions per image N
  float step = 1.0f;     // quantisation step q

  bool operator==(const VocabularyInfo& o) const {
    return model_id == o.model_id && blob == o.blob && top_n == o.top_n && step == o.step;
  }
  std::string ToString() const;
};

// Immutable after construction; safe to share between threads.
class Vocabulary {
 public:
  Vocabulary() = default;
  // centroids: V x K row-major. Throws on a size mismatch or non-finite values.
  Vocabulary(VocabularyInfo info, int V, int K, std::vector<float> centroids);

  int V() const { return V_; }
  int K() const { return K_; }
  const VocabularyInfo& info() const { return info_; }
  const std::vector<float>& centroids() const { return centroids_; }
  const float* word(int u) const { return centroids_.data() + static_cast<size_t>(u) * K_; }

  // Nearest word of each of the n rows of `features` (n x K); ties to the lower index.
  std::vector<int32_t> Assign(const float* features, int n) const;

  // Throws, naming both sides, when this vocabulary was learned for other features.
  void CheckCompatible(const VocabularyInfo& features_info, int K) const;

  // Identity of the vocabulary (CRC-32 of its serialised contents, 8 hex digits); set when it is
  // written or read, empty for a vocabulary that was never serialised.
  const std::string& id() const { return id_; }
  void set_id(std::string id) { id_ = std::move(id); }

 private:
  VocabularyInfo info_;
  int V_ = 0;
  int K_ = 0;
  std::vector<float> centroids_;
  std::vector<double> sq_norms_;
  std::string id_;
};

}  // namespace vpr
