#include <cstdio>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
#include "rerank/region_code.h"

namespace vpr::cli {

int RunEncode(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr encode --vocab FILE --images DIR --out FILE [flags]\n"
                "  Computes the Region-VLAD descriptor of every image in DIR (file-name order), with its\n"
                "  region signature for spatial re-ranking (vpr eval --rerank).\n"
                "  --images DIR        image folder\n"
                "  --out FILE          descriptor file to write (read by vpr eval)\n%s",
                kEncoderFlagsHelp);
    return 0;
  }
  flags.AllowOnly({"help", "vocab", "model", "norm", "power", "threads", "max-pixels", "images", "out"});
  const LoadedVocabulary lv = LoadVocabularyAndModel(flags);
  const VladOptions vlad = VladOptionsFromFlags(flags);
  const std::vector<std::string> images = ListImages(flags.Required("images"));
  const std::string out = flags.Required("out");
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, vlad);
  int zeros = 0;
  DescriptorSet set;
  set.descriptors =
      EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsFromFlags(flags, "encode"), &zeros, &set.signatures);
  set.region_code = kRegionCodeName;
  set.vocabulary_id = lv.vocabulary.id();
  set.normalization = ToString(vlad.normalization);
  set.V = lv.vocabulary.V();
  set.K = lv.vocabulary.K();
  size_t words = 0, signature_bytes = 0;
  for (const auto& p : images) set.names.push_back(BaseName(p));
  for (const auto& d : set.descriptors) words += d.words.size();
  for (const auto& g : set.signatures) signature_bytes += g.bytes();
  WriteDescriptorSet(out, set);
  const double n = static_cast<double>(set.descriptors.size());
  std::printf("wrote %s: %zu descriptors, vocabulary %s, %.1f non-empty words of %d on average\n"
              "  bytes per image: VLAD %.0f (fp32) / %.0f (half), region signature %.0f (%s)\n",
              out.c_str(), set.descriptors.size(), set.vocabulary_id.c_str(), static_cast<double>(words) / n, set.V,
              static_cast<double>(words) * set.K * 4 / n, static_cast<double>(words) * set.K * 2 / n,
              static_cast<double>(signature_bytes) / n, kRegionCodeName);
  if (zeros > 0) std::printf("warning: %d images gave an all-zero descriptor (no regions)\n", zeros);
  return 0;
}

}  // namespace vpr::cli
