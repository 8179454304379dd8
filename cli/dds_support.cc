#include "cli/dds_support.h"

#include <chrono>
#include <filesystem>

#include "dds/dds_flags.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
#include "rerank/region_code.h"
#include "util/check.h"
#include "util/flag_checks.h"
#include "util/log.h"

namespace vpr::cli {

void MatcherConnection::Bind(CLI::App& app) {
  client.name = "vpr-cli";
  dds::AddDdsFlags(app, &client.dds);
  app.add_option("--timeout-ms", timeout_ms, "how long to wait for the matcher, per request")
      ->type_name("MS")
      ->check(InRange(1, 3600 * 1000))
      ->group("DDS");
  app.add_option("--shards", client.shards,
                 "the matcher is split into N shards: wait for all N; 0 = as the answers say")
      ->type_name("N")
      ->check(InRange(0, 1024))
      ->group("DDS");
}

std::string ShardList(const std::vector<uint32_t>& shards) {
  std::string s;
  for (uint32_t i : shards) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s.empty() ? "none" : s;
}

std::unique_ptr<client::MatcherClient> Connect(const MatcherConnection& connection, const std::string& vocabulary_id,
                                               client::RequestTopic topic) {
  client::ClientOptions o = connection.client;
  o.vocabulary_id = vocabulary_id;
  o.topics = {topic};
  auto c = std::make_unique<client::MatcherClient>(o);
  const client::Millis timeout = connection.timeout();
  const client::ShardsReady ready = c->Handshake(timeout);
  if (ready.ready.empty()) throw Error(client::NoMatcherMessage(o.dds, timeout));
  if (!ready.complete())
    LogWarn("only shards ", ShardList(ready.ready), " of ", ready.shard_count, " answered within ", timeout.count(),
            " ms; answers will be partial");
  return c;
}

void InputSettings::Bind(CLI::App& app, bool single_image) {
  app.add_option("--descriptors", descriptors, "descriptor file made by vpr encode")
      ->type_name("FILE")
      ->check(InputFile());
  app.add_option("--images", images, "image folder, encoded here with the encoding flags")
      ->type_name("DIR")
      ->check(InputFolder());
  takes_image = single_image;
  if (single_image) app.add_option("--image", image, "one image, encoded here")->type_name("FILE")->check(InputFile());
  encoder.Bind(app, false);
}

void InputSettings::Check() const {
  const int given = !descriptors.empty() + !images.empty() + !image.empty();
  VPR_CHECK(given == 1, "give exactly one of --descriptors FILE, --images DIR", takes_image ? ", --image FILE" : "");
  VPR_CHECK(!descriptors.empty() || !encoder.vocab.empty(), "images are encoded here: give --vocab FILE");
  encoder.vlad.Check();
}

Inputs LoadInputs(const InputSettings& s) {
  Inputs in;
  if (!s.descriptors.empty()) {
    DescriptorSet set = ReadDescriptorSet(s.descriptors);
    in.vocabulary_id = set.vocabulary_id;
    in.names = std::move(set.names);
    in.descriptors = std::move(set.descriptors);
    in.origin = std::filesystem::path(s.descriptors).stem().string();
    // The matcher re-ranks with the signatures; a file without them (or of another region code) is
    // sent without, ranked by cosine.
    if (!set.signatures.empty() && set.region_code == kRegionCodeName) {
      in.signatures = std::move(set.signatures);
    } else {
      LogWarn("'", s.descriptors, "' ",
              set.signatures.empty() ? std::string("holds no region signatures")
                                     : "holds region signatures of code '" + set.region_code + "', not '" +
                                           kRegionCodeName + "'",
              ": sent without, re-ranking unavailable for them (re-encode with vpr encode)");
    }
    return in;
  }
  const LoadedVocabulary lv = LoadVocabularyAndModel(s.encoder);
  std::vector<std::string> images;
  if (!s.images.empty()) {
    images = ListImages(s.images);
    in.origin = std::filesystem::path(s.images).lexically_normal().filename().string();
    if (in.origin.empty()) in.origin = std::filesystem::path(s.images).parent_path().filename().string();
  } else {
    images = {s.image};
    in.origin = "image";
  }
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, s.encoder.vlad);
  in.descriptors = EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsOf(s.encoder, "encode"),
                                nullptr, &in.signatures);
  in.vocabulary_id = lv.vocabulary.id();
  for (const auto& p : images) in.names.push_back(BaseName(p));
  in.image_paths = std::move(images);
  return in;
}

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace vpr::cli
