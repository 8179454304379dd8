#include "matcher_flags.h"

#include <memory>

#include "decision_flags.h"
#include "dds/dds_flags.h"
#include "metrics/metrics_flags.h"
#include "request_validation.h"
#include "util/flag_checks.h"

namespace vpr::matcher {

void AddMatcherFlags(CLI::App& app, MatcherOptions* o) {
  app.add_option("--vocab", o->vocabulary_path, "vocabulary file; every descriptor must come from it (id, V, K)")
      ->type_name("FILE")
      ->required()
      ->check(InputFile());
  app.add_option("--database", o->database_path,
                 "snapshot loaded at start if it exists (refused if damaged or of another vocabulary), with its "
                 "journal FILE.journal; saved on 'save' and at a clean stop; locked (FILE.lock) so that no second matcher serves it; none = "
                 "memory only")
      ->type_name("FILE")
      ->check(OutputFile());
  app.add_flag("--salvage", o->salvage,
               "start even when FILE.journal is damaged in the middle: copy it aside, keep every intact record, "
               "report what was lost (docs/formats.md)");
  app.add_option("--id", o->matcher_id, "matcher id in answers, status and log lines")->type_name("NAME");
  app.add_option("--top-k", o->top_k, "matches per query when the query asks for 0")
      ->type_name("K")
      ->check(InRange(1, kMaxTopK));
  app.add_option("--status-period-ms", o->status_period_ms, "status publication period")->type_name("MS");
  app.add_option("--threads", o->threads, "query threads (searches run concurrently; enrolments apart)")
      ->type_name("N");
  app.add_option("--search-threads", o->search_threads, "threads one search may use; 0 = all cores")->type_name("N");
  app.add_flag("--half-precision", o->half_precision,
               "store the references' values as binary16: half the memory and the bytes a query reads; scores "
               "change by the rounding only (docs/scoring.md)");
  app.add_option("--latency-window", o->latency_window, "requests the status latency percentiles cover")
      ->type_name("N");
  app.add_option("--shards", o->shard.count, "the references are split over N matchers (1: unsharded)")
      ->type_name("N")
      ->check(InRange(1, kMaxShards))
      ->group("Sharding");
  app.add_option("--shard-index", o->shard.index,
                 "this matcher's shard, 0..N-1; each shard needs its own --database (docs/dds.md, Sharding)")
      ->type_name("I")
      ->check(InRange(0, kMaxShards - 1))
      ->group("Sharding");
  AddMetricsFlags(app, &o->metrics);
  dds::AddDdsFlags(app, &o->dds);
  // The decision flags resolve against --shards once everything is parsed.
  auto decision = std::make_shared<DecisionFlags>();
  AddDecisionFlags(app, decision.get());
  app.final_callback([o, decision] {
    o->decision = DecisionOptionsFrom(*decision, o->shard);
    o->Check();
  });
}

}  // namespace vpr::matcher
