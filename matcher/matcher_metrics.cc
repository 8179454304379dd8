#include "matcher_metrics.h"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <chrono>

#include "Answer.h"
#include "metrics/scraped_values.h"
#include "util/build_info.h"
#include "util/check.h"

namespace vpr::matcher {

namespace {

const char* OutcomeLabel(uint8_t kind) {
  switch (kind) {
    case vpr_msgs::msg::ANSWER_ENROLLED: return "enrolled";
    case vpr_msgs::msg::ANSWER_MATCHES: return "matches";
    case vpr_msgs::msg::ANSWER_ERROR: return "error";
    case vpr_msgs::msg::ANSWER_DONE: return "done";
    case vpr_msgs::msg::ANSWER_MAPPED: return "mapped";
    default: return "other";
  }
}

// Every trigger's series exist from the start (at 0), so that increase() and alerts see the first one.
constexpr CheckpointTrigger kTriggers[] = {CheckpointTrigger::kRequested, CheckpointTrigger::kAutomatic,
                                           CheckpointTrigger::kFormatUpgrade};
// 1 ms .. 10 min: a small database checkpoints in milliseconds, a million references (~40 GB) in minutes.
const prometheus::Histogram::BucketBoundaries& CheckpointBuckets() {
  static const prometheus::Histogram::BucketBoundaries buckets{0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 1,  2.5,
                                                               5,     10,   30,   60,  120, 300, 600};
  return buckets;
}

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

MatcherMetrics::MatcherMetrics(const MetricsOptions& options, const std::string& matcher_id)
    : matcher_id_(matcher_id), endpoint_(options) {
  prometheus::Registry& registry = endpoint_.registry();
  const prometheus::Labels id{{"matcher", matcher_id}};
  answers_ = &prometheus::BuildCounter()
                  .Name("vpr_matcher_answers_total")
                  .Help("Requests answered, by outcome: enrolled, matches (queries), mapped, done (commands, pings), error")
                  .Labels(id)
                  .Register(registry);
  rejections_ = &prometheus::BuildCounter()
                     .Name("vpr_matcher_rejections_total")
                     .Help("Requests refused (answered with an error), by reason")
                     .Labels(id)
                     .Register(registry);
  latency_ = &prometheus::BuildHistogram()
                  .Name("vpr_matcher_answer_latency_seconds")
                  .Help("Time from a request's receipt to its answer being written, by outcome")
                  .Labels(id)
                  .Register(registry);
  checkpoint_seconds_ = &prometheus::BuildHistogram()
                             .Name("vpr_matcher_checkpoint_duration_seconds")
                             .Help("Checkpoints completed (snapshot written, journal restarted), by trigger: "
                                   "requested (vpr save, clean stop), automatic (journal size), format_upgrade")
                             .Labels(id)
                             .Register(registry);
  checkpoint_held_ = &prometheus::BuildHistogram()
                          .Name("vpr_matcher_checkpoint_hold_seconds")
                          .Help("Of each completed checkpoint, how long changes (enrolments, removals) were held back")
                          .Labels(id)
                          .Register(registry);
  checkpoint_failures_ = &prometheus::BuildCounter()
                              .Name("vpr_matcher_checkpoint_failures_total")
                              .Help("Checkpoints that failed (the log line says why), by trigger")
                              .Labels(id)
                              .Register(registry);
  last_checkpoint_failure_ = &prometheus::BuildGauge()
                                  .Name("vpr_matcher_checkpoint_last_failure_timestamp_seconds")
                                  .Help("Unix time of the last failed checkpoint; 0 = none since start")
                                  .Labels(id)
                                  .Register(registry)
                                  .Add({});
  last_checkpoint_ = &prometheus::BuildGauge()
                          .Name("vpr_matcher_checkpoint_last_success_timestamp_seconds")
                          .Help("Unix time of the last completed checkpoint; 0 = none since start")
                          .Labels(id)
                          .Register(registry)
                          .Add({});
  for (CheckpointTrigger t : kTriggers) {
    const prometheus::Labels trigger{{"trigger", ToString(t)}};
    checkpoint_failures_->Add(trigger);
    checkpoint_seconds_->Add(trigger, CheckpointBuckets());
    checkpoint_held_->Add(trigger, CheckpointBuckets());
  }
}

MatcherMetrics::~MatcherMetrics() = default;

void MatcherMetrics::Serve(MatcherScrapeSources s) {
  auto values = std::make_shared<ScrapedValues>(std::vector<std::pair<std::string, std::string>>{{"matcher", matcher_id_}});
  values->AddFamily("vpr_matcher_info", "Constant 1; the labels say what this matcher serves", prometheus::MetricType::Gauge,
                    [v = s.vocabulary, shard = s.shard] {
                      return std::vector<ScrapedSample>{
                          {{{"vocabulary", v.id},
                            {"V", std::to_string(v.V)},
                            {"K", std::to_string(v.K)},
                            {"shard", std::to_string(shard.index)},
                            {"shards", std::to_string(shard.count)},
                            {"version", GetBuildInfo().version}},
                           1.0}};
                    });
  auto database = s.database;
  values->AddGauge("vpr_matcher_database_references", "References held by this matcher (this shard)",
                   [database] { return static_cast<double>(database().size()); });
  values->AddFamily("vpr_matcher_database_bytes",
                    "Memory held for the references, by part: values (descriptor rows), signatures (re-ranking "
                    "region signatures), total (everything allocated, both included)",
                    prometheus::MetricType::Gauge, [database] {
                      const DatabaseMemory m = database().Memory();
                      return std::vector<ScrapedSample>{{{{"part", "values"}}, static_cast<double>(m.value_bytes)},
                                                        {{{"part", "signatures"}}, static_cast<double>(m.signature_bytes)},
                                                        {{{"part", "total"}}, static_cast<double>(m.total_bytes)}};
                    });
  auto counters = s.counters;
  values->AddCounter("vpr_matcher_references_added_total", "References added (enrolments and maps stored)",
                     [counters] { return static_cast<double>(counters().enrolments); });
  values->AddCounter("vpr_matcher_enrolment_duplicates_total",
                     "Enrolments answered with the reference already stored under their key (retries), nothing added",
                     [counters] { return static_cast<double>(counters().duplicates); });
  values->AddCounter("vpr_matcher_queries_total", "Queries and maps answered with matches",
                     [counters] { return static_cast<double>(counters().queries); });
  values->AddCounter("vpr_matcher_not_mine_total", "Enrolments left to the shard that owns them (sharded matchers)",
                     [counters] { return static_cast<double>(counters().not_mine); });
  auto refused_samples = s.refused_samples;
  values->AddCounter("vpr_matcher_refused_samples_total",
                     "DDS samples refused before decoding: over a wire bound or undecodable (Fast DDS's drops included)",
                     [refused_samples] { return static_cast<double>(refused_samples()); });
  auto refused_participants = s.refused_participants;
  values->AddCounter("vpr_matcher_refused_participants_total",
                     "DDS participants refused by DDS-Security authentication (0 unsecured)",
                     [refused_participants] { return static_cast<double>(refused_participants()); });
  if (s.journal_bytes) {
    auto bytes = s.journal_bytes;
    auto records = s.journal_records;
    values->AddGauge("vpr_matcher_journal_bytes", "Size of the journal file (header included), since the last checkpoint",
                     [bytes] { return static_cast<double>(bytes()); });
    values->AddGauge("vpr_matcher_journal_records", "Records in the journal (changes since the last checkpoint)",
                     [records] { return static_cast<double>(records()); });
  }
  endpoint_.Add(std::move(values));
}

void MatcherMetrics::ObserveAnswer(uint8_t answer_kind, double seconds) {
  const prometheus::Labels outcome{{"outcome", OutcomeLabel(answer_kind)}};
  // 0.1 ms .. 10 s: a query of a small database answers in well under a millisecond, a durable
  // enrolment waits for a sync, a checkpoint may hold changes back for seconds.
  static const prometheus::Histogram::BucketBoundaries kBuckets{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005,
                                                                0.01,   0.025,   0.05,   0.1,   0.25,   0.5,
                                                                1,      2.5,     5,      10};
  // The latency first: a scrape that sees the answer counted sees its latency too.
  latency_->Add(outcome, kBuckets).Observe(seconds);
  answers_->Add(outcome).Increment();
}

void MatcherMetrics::CountRejection(const std::string& reason) {
  rejections_->Add({{"reason", reason.empty() ? "other" : reason}}).Increment();
}

void MatcherMetrics::ObserveCheckpoint(const CheckpointReport& report) {
  const prometheus::Labels trigger{{"trigger", ToString(report.trigger)}};
  if (!report.ok) {
    checkpoint_failures_->Add(trigger).Increment();
    last_checkpoint_failure_->Set(UnixSeconds());
    return;
  }
  checkpoint_seconds_->Add(trigger, CheckpointBuckets()).Observe(report.seconds);
  checkpoint_held_->Add(trigger, CheckpointBuckets()).Observe(report.held_seconds);
  last_checkpoint_->Set(UnixSeconds());
}

}  // namespace vpr::matcher
