// What the extractor's integration tests share: the shared squeezenet1.1_places365 model (the tests
// skip without it), a small vocabulary trained here from a few Gardens Point frames with the
// library, the library's own offline encoding to compare the service against, and a DDS domain per
// test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Descriptor.h"
#include "cnn/feature_network.h"
#include "cnn/model_spec.h"
#include "io/image_folder.h"
#include "io/vocabulary_file.h"
#include "pipeline/place_encoder.h"
#include "pipeline/traverse_encoder.h"
#include "testing/child_process.h"
#include "testing/dds_domain.h"
#include "vlad/kmeans.h"

namespace vpr::extractor_testing {

using vpr::testing::ChildProcess;

inline const char* kModel = "squeezenet1.1_places365";

inline std::string SharedDir() {
  const char* env = std::getenv("VPR_SHARED_DIR");
  return env && *env ? env : "../shared";
}
inline std::string GardensPoint(const std::string& traverse) {
  return SharedDir() + "/datasets/gardens_point_walking/" + traverse;
}
// Empty when the model and the Gardens Point frames are there, else why the test is skipped.
inline std::string MissingData() {
  if (!std::filesystem::is_directory(SharedDir() + "/models/" + kModel))
    return SharedDir() + "/models/" + kModel + " is absent (set VPR_SHARED_DIR)";
  for (const char* traverse : {"day_right", "day_left"})
    if (!std::filesystem::is_directory(GardensPoint(traverse)))
      return GardensPoint(traverse) + " is absent (set VPR_SHARED_DIR)";
  return "";
}

// A vocabulary of V=16 words learned from 4 day_right frames (N=50 regions each, q=1), written to a
// file, with an encoder for the offline route. Built once per test program.
struct TrainedVocabulary {
  std::string dir;
  std::string path;
  ModelSpec spec;
  Vocabulary vocabulary;
  std::unique_ptr<PlaceEncoder> encoder;

  static TrainedVocabulary& Get() {
    static TrainedVocabulary* v = [] {
      auto* t = new TrainedVocabulary;
      t->dir = (std::filesystem::temp_directory_path() / ("vpr_extractor_vocab_" + std::to_string(::getpid()))).string();
      std::filesystem::create_directories(t->dir);
      t->path = t->dir + "/test.vocab";
      t->spec = FindModelSpec(kModel);
      const RegionOptions regions{50, 1.f};
      std::vector<std::string> frames = ListImages(GardensPoint("day_right"));
      frames = {frames[0], frames[50], frames[100], frames[150]};
      TraverseOptions traverse;
      traverse.show_progress = false;
      const RegionalFeatureSet f = CollectRegionalFeatures(t->spec, t->spec.default_blob, frames, regions, traverse);
      KMeansOptions km;
      km.clusters = 16;
      km.max_iterations = 20;
      KMeansResult r = KMeans(f.data.data(), f.n, f.K, km);
      t->vocabulary = Vocabulary({kModel, t->spec.default_blob, regions.top_n, regions.step}, km.clusters, f.K,
                                 std::move(r.centroids));
      WriteVocabulary(t->path, t->vocabulary);
      t->encoder = std::make_unique<PlaceEncoder>(t->vocabulary, regions, VladOptions{});
      std::atexit([] { std::filesystem::remove_all(v->dir); });
      return t;
    }();
    return *v;
  }

  // The library's descriptor of a BGR image, independently of the service.
  VladDescriptor Encode(const cv::Mat& bgr) const {
    FeatureNetwork net(spec);
    return encoder->Encode(net.Compute(bgr));
  }
  // `signatures` (optional): each file's region signature, from the same regions.
  std::vector<VladDescriptor> EncodeFiles(const std::vector<std::string>& files,
                                          std::vector<RegionSignature>* signatures = nullptr) const {
    TraverseOptions traverse;
    traverse.threads = 1;
    traverse.show_progress = false;
    return EncodeImages(spec, spec.default_blob, files, *encoder, traverse, nullptr, signatures);
  }

 private:
  TrainedVocabulary() = default;
};

// The wire descriptor `msg` carries exactly `expected`: same shape and words, values within 1e-6.
inline void ExpectSameDescriptor(const vpr_msgs::msg::Descriptor& msg, const VladDescriptor& expected,
                                 const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(msg.num_words(), static_cast<uint32_t>(expected.V));
  EXPECT_EQ(msg.dim(), static_cast<uint32_t>(expected.K));
  ASSERT_EQ(msg.words(), expected.words);
  ASSERT_EQ(msg.values().size(), expected.values.size());
  size_t bad = 0;
  for (size_t i = 0; i < expected.values.size(); ++i)
    if (!(std::fabs(msg.values()[i] - expected.values[i]) <= 1e-6f) && bad++ < 5)
      ADD_FAILURE() << "value " << i << ": " << msg.values()[i] << " vs " << expected.values[i];
  EXPECT_EQ(bad, 0u);
}

// This test's own DDS domain (tests/common/testing/dds_domain.h).
inline int TestDomain() { return vpr::testing::ClaimTestDomain(); }

// The numbers of vpr-extractor's summary line that starts with `label`: received, encoded, published,
// dropped, lost, failed (empty when there is no such line).
inline std::vector<uint64_t> SummaryCounts(const std::string& output, const std::string& label) {
  const size_t at = output.rfind(label + ": received ");
  if (at == std::string::npos) return {};
  unsigned long long c[6];
  if (std::sscanf(output.c_str() + at + label.size(),
                  ": received %llu, encoded %llu, published %llu, dropped %llu, lost %llu, failed %llu", &c[0], &c[1],
                  &c[2], &c[3], &c[4], &c[5]) != 6)
    return {};
  return {c[0], c[1], c[2], c[3], c[4], c[5]};
}

}  // namespace vpr::extractor_testing
