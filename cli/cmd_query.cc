#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "cli/query_montage.h"
#include "util/check.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

client::QueryOptions BestMatchOnly() {
  client::QueryOptions o;
  o.k = 1;
  return o;
}

// What `vpr query` is told.
struct QuerySettings {
  InputSettings inputs;  // --descriptors FILE | --images DIR | --image FILE (+ encoding flags)
  // --top-k (here 1 by default: the best match), --include-source, --exclude-source,
  // --exclude-recent-frames; exclude_recent_ns comes from exclude_recent_seconds.
  client::QueryOptions query = BestMatchOnly();
  double exclude_recent_seconds = 0;  // --exclude-recent-seconds: the source's references younger than this
  std::string source;                 // --source NAME: the queries' own source; query i is its frame i
  MatcherConnection connection;       // DDS flags, --timeout-ms, --shards
  QueryMontageSettings montage;       // --montage FILE, --reference-images, --query-images

  void Check() const;
};

void QuerySettings::Check() const {
  inputs.Check();
  montage.Check(inputs);
  VPR_CHECK(query.k >= 1, "--top-k must be at least 1, got ", query.k);
  VPR_CHECK(query.exclude_recent_frames >= 0, "--exclude-recent-frames must be >= 0, got ",
            query.exclude_recent_frames);
  VPR_CHECK(exclude_recent_seconds >= 0 && exclude_recent_seconds < 9e9,
            "--exclude-recent-seconds must be in [0, 9e9), got ", exclude_recent_seconds);
  VPR_CHECK((query.exclude_recent_frames == 0 && exclude_recent_seconds == 0) || !source.empty(),
            "--exclude-recent-frames and --exclude-recent-seconds need --source (whose recent frames to leave out)");
}

int Query(const QuerySettings& s) {
  const Inputs in = LoadInputs(s.inputs);
  client::QueryOptions o = s.query;
  o.exclude_recent_ns = static_cast<int64_t>(s.exclude_recent_seconds * 1e9);
  const client::Millis timeout = s.connection.timeout();
  // Prepared before anything is sent: a missing image or flag fails the command first.
  std::unique_ptr<QueryMontage> montage;
  if (!s.montage.path.empty()) montage = std::make_unique<QueryMontage>(s.montage, s.inputs, in);
  auto c = Connect(s.connection, in.vocabulary_id, client::RequestTopic::kQueries);
  int known = 0;
  size_t partial = 0;
  double total_round_trip_ms = 0;
  for (size_t i = 0; i < in.descriptors.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    client::QueryAnswer a;
    try {
      client::ReferenceFields f;
      f.source = s.source;
      f.frame = static_cast<int64_t>(i);
      f.stamp_ns = NowNs();
      f.frame_id = in.names[i];
      f.regions = in.SignatureOf(i);
      a = c->Query(in.descriptors[i], o, timeout, f);
    } catch (const Error& e) {
      Fail(in.names[i], ": ", e.what());
    }
    const double round_trip_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_round_trip_ms += round_trip_ms;
    known += a.known_place;
    if (a.partial) {
      ++partial;
      std::printf("%s: partial: shards %s of %u answered (%s)\n", in.names[i].c_str(),
                  ShardList(a.shards_answered).c_str(), a.shard_count, a.error.c_str());
    }
    if (montage) montage->Add(i, a);
    if (a.matches.empty()) {
      std::printf("%s: no reference (database size %llu) -> new place\n", in.names[i].c_str(),
                  static_cast<unsigned long long>(a.database_size));
      continue;
    }
    for (size_t r = 0; r < a.matches.size(); ++r) {
      const client::MatchInfo& m = a.matches[r];
      const std::string lead = r == 0 ? in.names[i] + ": best" : "    #" + std::to_string(r + 1);
      std::printf("%s reference %llu (source '%s' frame %lld, %s) score %.4f (cosine %.4f, %u inliers)", lead.c_str(),
                  static_cast<unsigned long long>(m.reference_id), m.source.c_str(), static_cast<long long>(m.frame),
                  m.metadata.c_str(), m.score, m.cosine, m.inliers);
      if (r == 0) {
        std::printf(" -> %s (%s %.4f %s %.4f) [match %.2f ms, round trip %.2f ms]\n",
                    a.known_place ? "known place" : "new place", a.decided_on.c_str(), a.decision_value,
                    a.known_place ? ">=" : "<", a.threshold, a.match_ms, round_trip_ms);
        std::printf("    margin %.4f%s", a.margin, a.reranked ? ", re-ranked" : ", not re-ranked");
        if (a.sequence_valid)
          std::printf("; sequence of %u: reference %llu (source '%s' frame %lld) score %.4f margin %.4f",
                      a.sequence_length, static_cast<unsigned long long>(a.sequence_reference_id),
                      a.sequence_reference_source.c_str(), static_cast<long long>(a.sequence_reference_frame),
                      a.sequence_score, a.sequence_margin);
      }
      std::printf("\n");
    }
  }
  std::printf("%zu queries: %d known places, %zu new; mean round trip %.2f ms\n", in.descriptors.size(), known,
              in.descriptors.size() - known,
              in.descriptors.empty() ? 0.0 : total_round_trip_ms / in.descriptors.size());
  if (partial > 0) std::printf("%zu partial answers (some shard did not answer)\n", partial);
  if (montage) std::printf("%s\n", montage->Write().c_str());
  return 0;
}

}  // namespace

void AddQueryCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app =
      AddCommand(vpr, "query", "ask a running vpr-matcher for the best references of images or descriptors");
  Explain(app, 
      "Asks a running vpr-matcher for the best references of each query and prints them. With "
      "shards, every shard answers and the answers are merged; a query some shard did not answer "
      "within --timeout-ms is printed with a 'partial' line naming them.");
  auto s = std::make_shared<QuerySettings>();
  s->inputs.Bind(*app, true);
  CLI::Option* top_k = app->add_option("--top-k", s->query.k, "matches printed per query")->type_name("K");
  Deprecate(app->add_option("--k", s->query.k)->excludes(top_k), "--top-k");
  app->add_option("--include-source", s->query.include_sources, "only references of this source")
      ->type_name("S")
      ->allow_extra_args(false);
  app->add_option("--exclude-source", s->query.exclude_sources, "never references of this source")
      ->type_name("S")
      ->allow_extra_args(false);
  app->add_option("--source", s->source, "the queries' own source (robot/camera); query i is its frame i")
      ->type_name("NAME");
  app->add_option("--exclude-recent-frames", s->query.exclude_recent_frames,
                  "leave out the source's own references among its last M frames before each query's frame "
                  "(loop closure; needs --source)")
      ->type_name("M");
  app->add_option("--exclude-recent-seconds", s->exclude_recent_seconds,
                  "leave out the source's own references younger than S seconds (needs --source)")
      ->type_name("S");
  s->connection.Bind(*app);
  s->montage.Bind(*app);
  app->final_callback([s] { s->Check(); });
  commands.push_back({app, [s] { return Query(*s); }});
}

}  // namespace vpr::cli
