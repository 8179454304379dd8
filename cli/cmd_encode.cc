#include <cstdio>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
#include "rerank/region_code.h"
#include "util/command_line.h"
#include "util/flag_checks.h"
#include "util/log.h"

namespace vpr::cli {

namespace {

// What `vpr encode` is told.
struct EncodeSettings {
  EncoderSettings encoder;  // --vocab (required), --model, --norm, --power, --workers
  std::string images;       // --images DIR: image folder, encoded in file-name order
  std::string out;          // --out FILE: descriptor file to write (.vdesc)
};

int Encode(const EncodeSettings& e) {
  const LoadedVocabulary lv = LoadVocabularyAndModel(e.encoder);
  const std::vector<std::string> images = ListImages(e.images);
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, e.encoder.vlad);
  int zeros = 0;
  DescriptorSet set;
  set.descriptors = EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsOf(e.encoder, "encode"), &zeros,
                                 &set.signatures);
  set.region_code = kRegionCodeName;
  set.vocabulary_id = lv.vocabulary.id();
  set.normalization = ToString(e.encoder.vlad.normalization);
  set.V = lv.vocabulary.V();
  set.K = lv.vocabulary.K();
  size_t words = 0, signature_bytes = 0;
  for (const auto& p : images) set.names.push_back(BaseName(p));
  for (const auto& d : set.descriptors) words += d.words.size();
  for (const auto& g : set.signatures) signature_bytes += g.bytes();
  WriteDescriptorSet(e.out, set);
  const double n = static_cast<double>(set.descriptors.size());
  std::printf(
      "wrote %s: %zu descriptors, vocabulary %s, %.1f non-empty words of %d on average\n"
      "  bytes per image: VLAD %.0f (fp32) / %.0f (half), region signature %.0f (%s)\n",
      e.out.c_str(), set.descriptors.size(), set.vocabulary_id.c_str(), static_cast<double>(words) / n, set.V,
      static_cast<double>(words) * set.K * 4 / n, static_cast<double>(words) * set.K * 2 / n,
      static_cast<double>(signature_bytes) / n, kRegionCodeName);
  if (zeros > 0) LogWarn(zeros, " images gave an all-zero descriptor (no regions)");
  return 0;
}

}  // namespace

void AddEncodeCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "encode", "compute the descriptors of an image folder into a descriptor file");
  Explain(app,
          "Computes the Region-VLAD descriptor of every image in --images (file-name order), with its region "
          "signature for spatial re-ranking (vpr eval --rerank), into a descriptor file (.vdesc) that vpr eval, "
          "enrol and query read.");
  auto e = std::make_shared<EncodeSettings>();
  app->add_option("--images", e->images, "image folder")->type_name("DIR")->required()->check(InputFolder());
  app->add_option("--out", e->out, "descriptor file to write (.vdesc)")
      ->type_name("FILE")
      ->required()
      ->check(OutputFile());
  e->encoder.Bind(*app, true);
  app->final_callback([e] { e->encoder.vlad.Check(); });
  commands.push_back({app, [e] { return Encode(*e); }});
}

}  // namespace vpr::cli
