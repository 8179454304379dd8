#include "cli/query_montage.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/eval_montage.h"
#include "cnn/feature_network.h"
#include "rerank/spatial_match.h"
#include "util/check.h"
#include "util/flag_checks.h"

namespace vpr::cli {

namespace fs = std::filesystem;

void QueryMontageSettings::Bind(CLI::App& app) {
  const std::string group = "Montage";
  app.add_option("--montage", path,
                 "write a PNG of each query beside the reference the matcher chose, with the inlier region matches "
                 "drawn (needs --reference-images and --vocab)")
      ->type_name("FILE")
      ->group(group);
  app.add_option("--reference-images", reference_images,
                 "the enrolled images, found by the file name each reference was enrolled with (its frame_id)")
      ->type_name("DIR")
      ->check(InputFolder())
      ->group(group);
  app.add_option("--query-images", query_images, "the images of a --descriptors file (by its file names)")
      ->type_name("DIR")
      ->check(InputFolder())
      ->group(group);
  app.add_option("--montage-tolerance", tolerance,
                 "cells: the displacement tolerance the matcher re-ranks with (its --rerank-tolerance)")
      ->type_name("CELLS")
      ->group(group);
}

void QueryMontageSettings::Check(const InputSettings& inputs) const {
  if (path.empty()) {
    VPR_CHECK(reference_images.empty() && query_images.empty(),
              "--reference-images and --query-images go with --montage FILE");
    return;
  }
  VPR_CHECK(!reference_images.empty(), "--montage needs --reference-images DIR (the enrolled images)");
  VPR_CHECK(!inputs.encoder.vocab.empty(), "--montage needs --vocab (its model and blob place the regions)");
  VPR_CHECK(inputs.descriptors.empty() || !query_images.empty(),
            "--montage with --descriptors needs --query-images DIR (the folder of its images)");
  VPR_CHECK(!inputs.descriptors.empty() || query_images.empty(), "--query-images is for --descriptors files");
  VPR_CHECK(std::isfinite(tolerance) && tolerance >= 0.f, "--montage-tolerance must be >= 0 cells, got ", tolerance);
  const fs::path parent = fs::absolute(path).parent_path();
  VPR_CHECK(fs::is_directory(parent), "--montage '", path, "': folder '", parent.string(), "' does not exist");
}

QueryMontage::QueryMontage(const QueryMontageSettings& settings, const InputSettings& inputs, const Inputs& in)
    : settings_(settings), inputs_(inputs), in_(in) {
  VPR_CHECK(in.names.size() <= kMaxMontageQueries, "--montage draws one pair per query: at most ",
            kMaxMontageQueries, " queries, got ", in.names.size(), " (vpr eval --montage N for a traverse)");
  VPR_CHECK(!in.names.empty(), "--montage: no queries");
  if (!in.image_paths.empty()) {
    query_images_ = in.image_paths;
  } else {
    for (const std::string& name : in.names) {
      const std::string p = (fs::path(settings.query_images) / name).string();
      VPR_CHECK(fs::is_regular_file(p), "--query-images '", settings.query_images, "': no image '", name,
                "' (the descriptor file names it)");
      query_images_.push_back(p);
    }
  }
  model_ = LoadVocabularyAndModel(inputs.encoder);
  VPR_CHECK(model_.vocabulary.id() == in.vocabulary_id, "--montage: --vocab '", inputs.encoder.vocab,
            "' is vocabulary ", model_.vocabulary.id(), ", the queries are of ", in.vocabulary_id);
  geometry_ = CellGeometryOf(model_, query_images_.front(), inputs.encoder.max_pixels);
  section_.title = "the matcher's best reference";
}

namespace {

std::string Fixed(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

}  // namespace

void QueryMontage::Add(size_t i, const client::QueryAnswer& a) {
  if (a.matches.empty()) return;
  const client::MatchInfo& best = a.matches.front();
  VPR_CHECK(!best.frame_id.empty(), "--montage: reference ", best.reference_id, " (source '", best.source,
            "' frame ", best.frame, ") was enrolled without a file name (frame_id): its image cannot be found");
  const fs::path reference_path = fs::path(settings_.reference_images) / fs::path(best.frame_id).filename();
  VPR_CHECK(fs::is_regular_file(reference_path), "--reference-images '", settings_.reference_images,
            "': no image '", reference_path.filename().string(), "' (reference ", best.reference_id, " of source '",
            best.source, "' was enrolled as it)");

  MontagePair p;
  p.heading = "query " + in_.names[i] + "  ->  reference " + std::to_string(best.reference_id) + " (source '" +
              best.source + "' frame " + std::to_string(best.frame) + ") " + reference_path.filename().string();
  p.scores = a.decided_on + " " + Fixed(a.decision_value) + (a.known_place ? " known place" : " new place") +
             "   cosine " + Fixed(best.cosine) + "   score " + Fixed(best.score);
  p.query_image = ReadImage(query_images_[i], inputs_.encoder.max_pixels);
  p.reference_image = ReadImage(reference_path.string(), inputs_.encoder.max_pixels);
  const RegionSignature query_regions = in_.SignatureOf(i);
  if (!query_regions.empty()) {
    // The reference's regions as the extractor found them: the same model, blob and vocabulary.
    const VocabularyInfo& info = model_.vocabulary.info();
    const PlaceEncoder encoder(model_.vocabulary, {info.top_n, info.step}, inputs_.encoder.vlad);
    TraverseOptions quiet = TraverseOptionsOf(inputs_.encoder, "montage");
    quiet.threads = 1;
    quiet.show_progress = false;
    std::vector<RegionSignature> reference_regions;
    EncodeImages(model_.spec, info.blob, {reference_path.string()}, encoder, quiet, nullptr, &reference_regions);
    const SpatialMatch match = VerifySpatially(query_regions, reference_regions.front(), settings_.tolerance);
    p.query_regions = query_regions;
    p.reference_regions = reference_regions.front();
    p.inliers = match.inlier_pairs;
    p.scores += "   inliers " + std::to_string(match.inliers) + " of " + std::to_string(query_regions.count) +
                " (matcher: " + std::to_string(best.inliers) + ")";
  }
  section_.pairs.push_back(std::move(p));
}

std::string QueryMontage::Write() const {
  VPR_CHECK(!section_.pairs.empty(), "--montage: no query was answered with a reference: nothing to draw");
  const std::string title = "vpr query: " + std::to_string(section_.pairs.size()) + " of " +
                            std::to_string(in_.names.size()) + " queries";
  WriteMontagePng(settings_.path, title, {section_}, geometry_);
  std::string line = "montage: " + settings_.path + " (" + std::to_string(section_.pairs.size()) + " pairs";
  for (const MontagePair& p : section_.pairs) line += "; " + std::to_string(p.inliers.size()) + " inliers drawn";
  return line + ")";
}

}  // namespace vpr::cli
