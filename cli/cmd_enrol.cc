#include <cstdio>
#include <map>
#include <memory>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "util/check.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

// What `vpr enrol` is told.
struct EnrolSettings {
  InputSettings inputs;          // --descriptors FILE | --images DIR (+ encoding flags)
  std::string source;            // --source NAME: the references' source; empty = the folder or file name
  bool allow_duplicate = false;  // --allow-duplicate: store even a (source, frame) already stored
  MatcherConnection connection;  // DDS flags, --timeout-ms, --shards
};

int Enrol(const EnrolSettings& e) {
  const Inputs in = LoadInputs(e.inputs);
  const std::string source = e.source.empty() ? in.origin : e.source;
  const client::Millis timeout = e.connection.timeout();
  auto c = Connect(e.connection, in.vocabulary_id, client::RequestTopic::kEnrolments);
  // Streamed: up to kWindow requests in flight, answers collected in order.
  constexpr size_t kWindow = 64;
  std::vector<uint64_t> sequence(in.descriptors.size());
  vpr_msgs::msg::Answer last;
  ReferenceId first_id = 0;
  size_t duplicates = 0;
  std::map<std::pair<uint32_t, std::string>, std::pair<size_t, uint64_t>> per_shard;  // -> (enrolled, db size)
  const int64_t now_ns = NowNs();
  for (size_t i = 0, collected = 0; collected < in.descriptors.size();) {
    if (i < in.descriptors.size() && i - collected < kWindow) {
      client::ReferenceFields f;
      f.source = source;
      f.frame = static_cast<int64_t>(i);
      f.stamp_ns = now_ns;
      f.frame_id = in.names[i];
      f.metadata = in.names[i];
      f.allow_duplicate = e.allow_duplicate;
      f.regions = in.SignatureOf(i);
      sequence[i] = c->SendEnrol(in.descriptors[i], f, timeout);
      ++i;
      continue;
    }
    last = c->WaitAnswer(sequence[collected], timeout);
    try {
      client::CheckAnswer(last, vpr_msgs::msg::ANSWER_ENROLLED);
    } catch (const Error& err) {
      Fail(in.names[collected], ": ", err.what());
    }
    if (collected == 0) first_id = last.reference_id();
    duplicates += last.duplicate();
    auto& shard = per_shard[{last.shard_index(), last.matcher_id()}];
    ++shard.first;
    shard.second = last.database_size();
    ++collected;
  }
  // A repeat of a stored (source, frame) is not stored again: the matcher answers with its id.
  const std::string repeats =
      duplicates == 0 ? ""
                      : "; " + std::to_string(duplicates) +
                            " were already stored (answered with their existing ids, nothing added)";
  if (per_shard.size() <= 1 && last.shard_count() <= 1) {
    std::printf("enrolled %zu references as source '%s' into matcher '%s' (ids %llu..%llu)%s; database size %llu\n",
                in.descriptors.size(), source.c_str(), last.matcher_id().c_str(),
                static_cast<unsigned long long>(first_id), static_cast<unsigned long long>(last.reference_id()),
                repeats.c_str(), static_cast<unsigned long long>(last.database_size()));
    return 0;
  }
  // Sharded: each reference went to the shard that owns it (docs/dds.md, "Sharding").
  std::printf("enrolled %zu references as source '%s' into %u shards%s:\n", in.descriptors.size(), source.c_str(),
              last.shard_count(), repeats.c_str());
  for (const auto& [key, counts] : per_shard)
    std::printf("  shard %u matcher '%s': %zu enrolled, database size %llu\n", key.first, key.second.c_str(),
                counts.first, static_cast<unsigned long long>(counts.second));
  return 0;
}

}  // namespace

void AddEnrolCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "enrol", "enrol images or descriptors as references of a running vpr-matcher");
  Explain(app, 
      "Enrols every descriptor as a reference of a running vpr-matcher (frame = position in the file "
      "or folder, metadata = image name).");
  auto e = std::make_shared<EnrolSettings>();
  e->inputs.Bind(*app, false);
  app->add_option("--source", e->source, "source (robot/camera) of the references; default: the folder or file name")
      ->type_name("NAME");
  app->add_flag("--allow-duplicate", e->allow_duplicate,
                "enrol even references whose (source, frame) is already stored (default: a repeat is answered "
                "with the stored reference's id, so a retry is safe)");
  e->connection.Bind(*app);
  app->final_callback([e] { e->inputs.Check(); });
  commands.push_back({app, [e] { return Enrol(*e); }});
}

}  // namespace vpr::cli
