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
#include "util/flag_checks.h"

namespace vpr::cli {

void MontageSettings::Bind(CLI::App& app) {
  const std::string group = "Montage (montage.png)";
  app.add_option("--montage", montage,
                 "also write montage.png: the N most and N least confident decisions, each query beside its "
                 "reference with the inlier region matches drawn")
      ->type_name("N")
      ->default_str("")
      ->check(InRange(1, 10000))
      ->group(group);
  montage_on_flag =
      app.add_option("--montage-on", montage_on,
                     "the decision whose confidence orders them: cosine, reranked, margin, sequence, sequence-margin")
          ->type_name("NAME")
          ->check(CLI::Validator(
              [](std::string& value) -> std::string {
                try {
                  ParseDecisionVariable(value);  // names the choices
                } catch (const Error& e) {
                  return e.what();
                }
                return "";
              },
              "", "decision"))
          ->group(group);
  app.add_option("--query-images", query_images,
                 "the images of a query descriptor file (their file names are in the file); --montage with "
                 "descriptor files also needs --vocab")
      ->type_name("DIR")
      ->check(InputFolder())
      ->group(group);
  app.add_option("--reference-images", reference_images, "the images of a reference descriptor file")
      ->type_name("DIR")
      ->check(InputFolder())
      ->group(group);
}

void MontageSettings::Check() const {
  VPR_CHECK(montage > 0 || (montage_on_flag->count() == 0 && query_images.empty() && reference_images.empty()),
            "--montage-on, --query-images and --reference-images go with --montage N");
}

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

EvalMontage EvalMontageOf(const MontageSettings& settings, const EncoderSettings& encoder,
                          const std::string& queries_path, const DescriptorSet& queries,
                          const std::string& references_path, const DescriptorSet& references) {
  EvalMontage m;
  if (settings.montage == 0) return m;
  m.count = settings.montage;
  m.decision = settings.montage_on;
  ParseDecisionVariable(m.decision);  // names the choices
  auto images = [&](const std::string& path, const DescriptorSet& set, const std::string& folder,
                    const std::string& flag) {
    if (std::filesystem::is_directory(path)) {
      VPR_CHECK(folder.empty(), "--", flag, " is for descriptor files; '", path, "' is an image folder already");
      return ImagePaths(path, set.names, "--" + std::string(path == queries_path ? "queries" : "references"));
    }
    VPR_CHECK(!folder.empty(), "--montage with the descriptor file '", path, "' needs --", flag,
              " DIR (the folder of its images)");
    return ImagePaths(folder, set.names, "--" + flag);
  };
  m.query_images = images(queries_path, queries, settings.query_images, "query-images");
  m.reference_images = images(references_path, references, settings.reference_images, "reference-images");
  VPR_CHECK(!encoder.vocab.empty(), "--montage needs --vocab (its model and blob place the regions in the images)");
  m.max_pixels = encoder.max_pixels;
  m.geometry = CellGeometryOf(LoadVocabularyAndModel(encoder), m.query_images.front(), m.max_pixels);
  return m;
}

CellGeometry CellGeometryOf(const LoadedVocabulary& lv, const std::string& image, uint64_t max_pixels) {
  FeatureNetwork net(lv.spec, lv.vocabulary.info().blob);
  const FeatureMaps maps = net.Compute(ReadImage(image, max_pixels));
  CellGeometry g;
  g.map_rows = maps.H;
  g.map_cols = maps.W;
  g.input_width = lv.spec.input_width;
  g.input_height = lv.spec.input_height;
  g.resize = lv.spec.resize;
  return g;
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
