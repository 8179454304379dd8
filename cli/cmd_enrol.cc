#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "delivery_report.h"
#include "delivery_window.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"
#include "util/log.h"

namespace vpr::cli {

namespace {

// What `vpr enrol` is told.
struct EnrolSettings {
  InputSettings inputs;          // --descriptors FILE | --images DIR (+ encoding flags)
  std::string source;            // --source NAME: the references' source; empty = the folder or file name
  bool allow_duplicate = false;  // --allow-duplicate: store even a (source, frame) already stored
  std::string not_stored_file;   // --not-stored FILE: the frames not stored, as CSV
  MatcherConnection connection;  // DDS flags, --timeout-ms, --shards
};

// The matcher's answers as they resolve the enrolments (on the delivery window's thread): the ids and
// database size of each shard, for the first line of the output.
class EnrolTally {
 public:
  void Add(const vpr_msgs::msg::Answer& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    Shard& s = shards_[{a.shard_index(), a.matcher_id()}];
    ++s.enrolled;
    s.database_size = std::max<uint64_t>(s.database_size, a.database_size());
    first_id_ = std::min<ReferenceId>(first_id_, a.reference_id());
    last_id_ = std::max<ReferenceId>(last_id_, a.reference_id());
    shard_count_ = std::max(shard_count_, a.shard_count());
  }
  // "enrolled 6 references as source 's' into matcher 'm' (ids 1..6); database size 6", or one line
  // per shard; `stored` of `total` were stored, `duplicates` of them already were.
  std::string Text(size_t stored, size_t total, size_t duplicates, const std::string& source) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string count = stored == total ? std::to_string(total) : detail::Concat(stored, " of ", total);
    // A repeat of a stored (source, frame) is not stored again: the matcher answers with its id.
    const std::string repeats =
        duplicates == 0 ? ""
                        : detail::Concat("; ", duplicates,
                                         " were already stored (answered with their existing ids, nothing added)");
    if (shards_.empty()) return detail::Concat("enrolled 0 of ", total, " references as source '", source, "'\n");
    if (shards_.size() <= 1 && shard_count_ <= 1) {
      const auto& [key, s] = *shards_.begin();
      return detail::Concat("enrolled ", count, " references as source '", source, "' into matcher '", key.second,
                            "' (ids ", first_id_, "..", last_id_, ")", repeats, "; database size ", s.database_size,
                            "\n");
    }
    // Sharded: each reference went to the shard that owns it (docs/dds.md, "Sharding").
    std::string text = detail::Concat("enrolled ", count, " references as source '", source, "' into ", shard_count_,
                                      " shards", repeats, ":\n");
    for (const auto& [key, s] : shards_)
      text += detail::Concat("  shard ", key.first, " matcher '", key.second, "': ", s.enrolled,
                             " enrolled, database size ", s.database_size, "\n");
    return text;
  }

 private:
  struct Shard {
    size_t enrolled = 0;
    uint64_t database_size = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<uint32_t, std::string>, Shard> shards_;
  ReferenceId first_id_ = std::numeric_limits<ReferenceId>::max();
  ReferenceId last_id_ = 0;
  uint32_t shard_count_ = 0;
};

// Every descriptor is sent through the delivery window the extractor uses (matcher/client/
// delivery_window.h) and counts as stored only on the matcher's own ENROLLED answer: exit 0 only
// when every one is stored (or was already).
int Enrol(const EnrolSettings& e) {
  const Inputs in = LoadInputs(e.inputs);
  const std::string source = e.source.empty() ? in.origin : e.source;
  client::ClientOptions o = e.connection.client;
  o.vocabulary_id = in.vocabulary_id;
  o.topics = {client::RequestTopic::kEnrolments};
  client::MatcherClient c(o);
  const client::Millis timeout = e.connection.timeout();
  const client::ShardsReady ready = c.Handshake(timeout);
  if (!ready.ready.empty() && !ready.complete())
    LogWarn("only shards ", ShardList(ready.ready), " of ", ready.shard_count, " answered within ", timeout.count(),
            " ms; the other shards' references will be unconfirmed");

  client::DeliveryReport report({source});
  EnrolTally tally;
  const int64_t now_ns = NowNs();
  auto info_of = [&](size_t i) {
    client::FrameInfo f;
    f.source = source;
    f.role = client::Role::kReference;
    f.frame = static_cast<int64_t>(i);
    f.stamp_ns = now_ns;
    f.frame_id = in.names[i];
    f.metadata = in.names[i];
    return f;
  };
  if (ready.ready.empty()) {
    LogError(client::NoMatcherMessage(o.dds, timeout));
    for (size_t i = 0; i < in.descriptors.size(); ++i) {
      client::FrameOutcome u;
      u.frame = info_of(i);
      u.outcome = client::Outcome::kUnconfirmed;
      u.reason = "never sent: no matcher answered the handshake within " + std::to_string(timeout.count()) +
                 " ms (--timeout-ms)";
      report.Add(u);
    }
  } else {
    client::DeliveryOptions delivery;
    delivery.max_in_flight = 64;
    // A matcher that answers nothing for --timeout-ms (paused, gone) ends the run: what it holds is
    // unconfirmed.
    delivery.give_up_after_ms = e.connection.timeout_ms;
    client::DeliveryWindow window(c, delivery, [&](const client::FrameOutcome& r, const vpr_msgs::msg::Answer* a) {
      if (a && (r.outcome == client::Outcome::kStored || r.outcome == client::Outcome::kDuplicate)) tally.Add(*a);
      report.Add(r);
    });
    // Re-sends are idempotent by the key; --allow-duplicate makes the key this run's own (stores again
    // what an earlier run stored, never twice within this run), as the extractor's --allow-duplicates.
    client::EnrolmentKeys keys;
    if (e.allow_duplicate) keys.run_prefix = c.client_id();
    for (size_t i = 0; i < in.descriptors.size(); ++i) {
      const client::FrameInfo info = info_of(i);
      client::ReferenceFields f = client::FieldsOf(info);
      f.regions = in.SignatureOf(i);
      f.idempotency_key = client::EnrolmentKey(info, keys);
      std::string error;
      if (!window.Submit(info, client::EnrolmentMessage(in.descriptors[i], in.vocabulary_id, f), &error)) {
        client::FrameOutcome u;
        u.frame = info;
        u.outcome = client::Outcome::kUnconfirmed;
        u.reason = error;
        report.Add(u);
      }
    }
    const size_t unconfirmed = window.Drain();
    if (unconfirmed > 0)
      LogWarn(unconfirmed, " enrolments got no answer from the matcher (it answered nothing for ", timeout.count(),
              " ms, --timeout-ms)");
  }
  const size_t stored = report.Count(client::Outcome::kStored) + report.Count(client::Outcome::kDuplicate);
  std::string text = tally.Text(stored, in.descriptors.size(), report.Count(client::Outcome::kDuplicate), source);
  int code = report.AllDelivered() ? 0 : 1;
  try {
    if (!e.not_stored_file.empty()) report.WriteNotDelivered(e.not_stored_file);
  } catch (const Error& err) {
    LogError(err.what());
    code = 1;
  }
  text += report.Summary(e.not_stored_file);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return code;
}

}  // namespace

void AddEnrolCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "enrol", "enrol images or descriptors as references of a running vpr-matcher");
  Explain(app,
      "Enrols every descriptor as a reference of a running vpr-matcher (frame = position in the file "
      "or folder, metadata = image name). Each counts as stored only when the matcher answers that it "
      "wrote it to its journal; exit 0 only when every one is stored (or already was), else 1 with "
      "the frames not stored listed (or written to --not-stored FILE). Running the same command again "
      "is safe: what is stored already is answered with its id, not stored twice.");
  auto e = std::make_shared<EnrolSettings>();
  e->inputs.Bind(*app, false);
  app->add_option("--source", e->source, "source (robot/camera) of the references; default: the folder or file name")
      ->type_name("NAME");
  app->add_flag("--allow-duplicate", e->allow_duplicate,
                "enrol even references whose (source, frame) is already stored (default: a repeat is answered "
                "with the stored reference's id, so a retry is safe)");
  app->add_option("--not-stored", e->not_stored_file,
                  "write the frames not stored as CSV (source,frame,frame_id,role,outcome,attempts,reason)")
      ->type_name("FILE")
      ->check(OutputFile());
  e->connection.Bind(*app);
  app->final_callback([e] { e->inputs.Check(); });
  commands.push_back({app, [e] { return Enrol(*e); }});
}

}  // namespace vpr::cli
