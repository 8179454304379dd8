#include "cli/eval_montage.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "cli/cli_support.h"
#include "cnn/feature_network.h"
#include "decision/decision_variable.h"
#include "util/check.h"

namespace vpr::cli {

const char* const kMontageFlags[] = {"montage", "montage-on", "query-images", "reference-images", nullptr};

const char* kMontageFlagsHelp =
    "  --montage N         also write montage.png: the N most and N least confident decisions, each\n"
    "                      query beside its reference with the inlier region matches drawn\n"
    "  --montage-on NAME   the decision whose confidence orders them (default margin; cosine, reranked,\n"
    "                      margin, sequence, sequence-margin)\n"
    "  --query-images DIR, --reference-images DIR  the images of descriptor files (their file names are\n"
    "                      in the files); --montage with descriptor files also needs --vocab\n";

namespace {

// One path per name: folder/name, each checked now.
std::vector<std::string> ImagePaths(const std::string& folder, const std::vector<std::string>& names,
                                    const std::string& flag) {
  VPR_CHECK(std::filesystem::is_directory(folder), flag, " '", folder, "' is not a folder");
  std::vector<std::string> paths;
  for (const std::string& name : names) {
    const std::string path = (std::filesystem::path(folder) / name).string();
    VPR_CHECK(std::filesystem::is_regular_file(path), flag, " '", folder, "': no image '", name,
              "' (the descriptor file names it)");
    paths.push_back(path);
  }
  return paths;
}

}  // namespace

EvalMontage EvalMontageFromFlags(const Flags& flags, const std::string& queries_path, const DescriptorSet& queries,
                                 const std::string& references_path, const DescriptorSet& references) {
  EvalMontage m;
  if (!flags.Has("montage")) {
    VPR_CHECK(!flags.Has("montage-on") && !flags.Has("query-images") && !flags.Has("reference-images"),
              "--montage-on, --query-images and --reference-images go with --montage N");
    return m;
  }
  m.count = flags.Int("montage", 0);
  VPR_CHECK(m.count >= 1, "--montage must be >= 1 decisions per column, got ", m.count);
  m.decision = flags.String("montage-on", m.decision);
  ParseDecisionVariable(m.decision);  // names the choices
  auto images = [&](const std::string& path, const DescriptorSet& set, const std::string& flag) {
    if (std::filesystem::is_directory(path)) {
      VPR_CHECK(!flags.Has(flag), "--", flag, " is for descriptor files; '", path, "' is an image folder already");
      return ImagePaths(path, set.names, "--" + std::string(path == queries_path ? "queries" : "references"));
    }
    VPR_CHECK(flags.Has(flag), "--montage with the descriptor file '", path, "' needs --", flag,
              " DIR (the folder of its images)");
    return ImagePaths(flags.String(flag, ""), set.names, "--" + flag);
  };
  m.query_images = images(queries_path, queries, "query-images");
  m.reference_images = images(references_path, references, "reference-images");
  VPR_CHECK(flags.Has("vocab"), "--montage needs --vocab (its model and blob place the regions in the images)");
  const LoadedVocabulary lv = LoadVocabularyAndModel(flags);
  FeatureNetwork net(lv.spec, lv.vocabulary.info().blob);
  m.max_pixels = TraverseOptionsFromFlags(flags, "").max_pixels;
  const FeatureMaps maps = net.Compute(ReadImage(m.query_images.front(), m.max_pixels));
  m.geometry.map_rows = maps.H;
  m.geometry.map_cols = maps.W;
  m.geometry.input_width = lv.spec.input_width;
  m.geometry.input_height = lv.spec.input_height;
  m.geometry.resize = lv.spec.resize;
  return m;
}

namespace {

const DecisionSamples& Find(const std::vector<DecisionSamples>& samples, const std::string& name) {
  for (const DecisionSamples& s : samples)
    if (s.name == name) return s;
  std::string known;
  for (const DecisionSamples& s : samples) known += (known.empty() ? "" : ", ") + s.name;
  Fail("--montage-on '", name, "': this evaluation scored only ", known,
       name.rfind("sequence", 0) == 0 ? " (sequence decisions need --sequence L)" : "");
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

MontagePair PairOf(int q, int rank, const DecisionSamples& chosen, const QueryDecision& d,
                   const TraverseDecisionOptions& options, const DescriptorSet& queries,
                   const DescriptorSet& references, const EvalMontage& m, const GroundTruth& gt) {
  const int r = chosen.rankings[static_cast<size_t>(q)].front();
  MontagePair p;
  const bool correct = gt.IsCorrect(q, r);
  p.verdict = correct ? 1 : -1;
  p.heading = "#" + std::to_string(rank) + "  query " + std::to_string(q) + " " + queries.names[q] + "  ->  reference " +
              std::to_string(r) + " " + references.names[r] + (correct ? "   correct" : "   wrong");
  p.scores = chosen.name + " " + Format("%.3f", chosen.values[static_cast<size_t>(q)]) + "   cosine " +
             Format("%.3f", Score(queries.descriptors[q], references.descriptors[r]));
  for (const Candidate& c : d.single.candidates) {
    if (static_cast<int>(c.id) != r) continue;
    if (d.single.reranked && c.inliers >= 0) p.scores += "   re-ranked " + Format("%.3f", c.score);
    if (d.single.candidates.front().id == c.id && chosen.name != "margin")
      p.scores += "   margin " + Format("%.3f", d.single.margin);
  }
  p.query_image = ReadImage(m.query_images[static_cast<size_t>(q)], m.max_pixels);
  p.reference_image = ReadImage(m.reference_images[static_cast<size_t>(r)], m.max_pixels);
  if (!queries.signatures.empty() && !references.signatures.empty()) {
    p.query_regions = queries.signatures[q];
    p.reference_regions = references.signatures[r];
    const SpatialMatch match = VerifySpatially(p.query_regions, p.reference_regions, options.single.tolerance);
    p.inliers = match.inlier_pairs;
    p.scores += "   inliers " + std::to_string(match.inliers) + " of " + std::to_string(p.query_regions.count) +
                " regions";
  }
  return p;
}

}  // namespace

std::string WriteEvalMontage(const EvalMontage& m, const TraverseDecisionOptions& options,
                             const std::vector<DecisionSamples>& samples, const std::vector<QueryDecision>& decisions,
                             const DescriptorSet& queries, const DescriptorSet& references, const GroundTruth& gt,
                             const std::string& out_dir) {
  const DecisionSamples& chosen = Find(samples, m.decision);
  std::vector<int> order(decisions.size());
  std::iota(order.begin(), order.end(), 0);
  // Most confident first (ties: the earlier query).
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return chosen.values[static_cast<size_t>(a)] > chosen.values[static_cast<size_t>(b)]; });
  const int n = std::min<int>(m.count, static_cast<int>(order.size()));
  MontageSection most{"most confident by " + m.decision, {}}, least{"least confident by " + m.decision, {}};
  for (int i = 0; i < n; ++i) {
    const int q = order[static_cast<size_t>(i)];
    most.pairs.push_back(PairOf(q, i + 1, chosen, decisions[q], options, queries, references, m, gt));
  }
  for (int i = 0; i < n; ++i) {
    const int q = order[order.size() - 1 - static_cast<size_t>(i)];
    least.pairs.push_back(
        PairOf(q, static_cast<int>(order.size()) - i, chosen, decisions[q], options, queries, references, m, gt));
  }
  const std::string path = out_dir + "/montage.png";
  const std::string title = "Region-VLAD decisions: " + std::to_string(decisions.size()) + " queries against " +
                            std::to_string(references.descriptors.size()) + " references, ground truth " +
                            gt.description();
  WriteMontagePng(path, title, {most, least}, m.geometry);
  return path;
}

}  // namespace vpr::cli
