// Pieces shared by the DDS commands of `vpr` (enrol, query, status, save, remove): how to reach the
// matcher, and the descriptors to send.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "matcher_client.h"
#include "rerank/region_signature.h"

namespace vpr::cli {

// Where the matcher is and how long to wait for it.
struct MatcherConnection {
  client::ClientOptions client;  // .dds: --domain, --dds-profiles, --dds-profile (dds/dds_flags.h); .shards: --shards
  int timeout_ms = 5000;         // --timeout-ms: how long to wait for the matcher, per request

  void Bind(CLI::App& app);
  client::Millis timeout() const { return client::Millis(timeout_ms); }
};

// A connected client: throws the no-matcher error when no shard completes the handshake within the
// timeout; goes on with a warning when only some do (their answers will be partial). `topic`: the
// request topic the command writes (and so the right it needs, docs/security.md).
std::unique_ptr<client::MatcherClient> Connect(const MatcherConnection& connection, const std::string& vocabulary_id,
                                               client::RequestTopic topic);

// "0,2" ("none" when empty).
std::string ShardList(const std::vector<uint32_t>& shards);

// The descriptors to send: a descriptor file (vpr encode), an image folder or (query) one image.
struct InputSettings {
  std::string descriptors;   // --descriptors FILE: made by vpr encode
  std::string images;        // --images DIR: encoded here with the encoder flags
  std::string image;         // --image FILE (query only): one image, encoded here
  EncoderSettings encoder;   // --vocab (for images), --model, --norm, --power, --workers
  bool takes_image = false;  // whether --image is a flag (Bind)

  void Bind(CLI::App& app, bool single_image);
  void Check() const;  // exactly one of them
};

struct Inputs {
  std::string vocabulary_id;
  std::vector<std::string> names;
  std::vector<VladDescriptor> descriptors;
  std::vector<RegionSignature> signatures;  // parallel to descriptors, or empty (a file without them)
  std::string origin;  // folder or file name: the default source
  std::vector<std::string> image_paths;  // the images encoded here, parallel to descriptors (none for a file)
  // The signature sent with descriptor i (none when the input has none).
  RegionSignature SignatureOf(size_t i) const { return i < signatures.size() ? signatures[i] : RegionSignature{}; }
};
Inputs LoadInputs(const InputSettings& settings);

// Now, in ns since the epoch (the stamp of what is sent).
int64_t NowNs();

}  // namespace vpr::cli
