#include "matcher_metrics.h"

#include <prometheus/collectable.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/histogram.h>
#include <prometheus/metric_family.h>
#include <prometheus/registry.h>

#include <exception>

#include "Answer.h"
#include "util/check.h"

namespace vpr::matcher {

void MetricsOptions::Check() const {
  VPR_CHECK(port >= 0 && port <= 65535, "--metrics-port must be in [0, 65535] (0 = off), got ", port);
  VPR_CHECK(!bind.empty(), "--metrics-bind is empty (an address such as 127.0.0.1 or 0.0.0.0)");
}

// The database size as a gauge read at scrape time, so it is never stale and costs nothing between
// scrapes.
class DatabaseSizeCollectable : public prometheus::Collectable {
 public:
  DatabaseSizeCollectable(std::string matcher_id, std::function<uint64_t()> size)
      : matcher_id_(std::move(matcher_id)), size_(std::move(size)) {}
  std::vector<prometheus::MetricFamily> Collect() const override {
    prometheus::MetricFamily family;
    family.name = "vpr_matcher_database_references";
    family.help = "References held by this matcher (this shard)";
    family.type = prometheus::MetricType::Gauge;
    prometheus::ClientMetric metric;
    metric.label.push_back({"matcher", matcher_id_});
    metric.gauge.value = static_cast<double>(size_());
    family.metric.push_back(metric);
    return {family};
  }

 private:
  const std::string matcher_id_;
  const std::function<uint64_t()> size_;
};

namespace {
const char* OutcomeLabel(uint8_t kind) {
  switch (kind) {
    case vpr::msg::ANSWER_ENROLLED: return "enrolled";
    case vpr::msg::ANSWER_MATCHES: return "matches";
    case vpr::msg::ANSWER_ERROR: return "error";
    case vpr::msg::ANSWER_DONE: return "done";
    default: return "other";
  }
}
}  // namespace

MatcherMetrics::MatcherMetrics(const MetricsOptions& options, const std::string& matcher_id,
                               std::function<uint64_t()> database_size)
    : address_(options.bind + ":" + std::to_string(options.port)),
      registry_(std::make_shared<prometheus::Registry>()),
      database_(std::make_shared<DatabaseSizeCollectable>(matcher_id, std::move(database_size))) {
  options.Check();
  const prometheus::Labels id{{"matcher", matcher_id}};
  answers_ = &prometheus::BuildCounter()
                  .Name("vpr_matcher_answers_total")
                  .Help("Requests answered, by outcome: enrolled, matches (queries), done (commands), error")
                  .Labels(id)
                  .Register(*registry_);
  rejections_ = &prometheus::BuildCounter()
                     .Name("vpr_matcher_rejections_total")
                     .Help("Requests refused (answered with an error), by reason")
                     .Labels(id)
                     .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("vpr_matcher_answer_latency_seconds")
                  .Help("Time from a request's receipt to its answer being written, by outcome")
                  .Labels(id)
                  .Register(*registry_);
  try {
    exposer_ = std::make_unique<prometheus::Exposer>(address_, 2);
  } catch (const std::exception& e) {
    Fail("cannot serve metrics on ", address_, " (--metrics-port, --metrics-bind): ", e.what());
  }
  exposer_->RegisterCollectable(registry_);
  exposer_->RegisterCollectable(database_);
}

MatcherMetrics::~MatcherMetrics() = default;

void MatcherMetrics::ObserveAnswer(uint8_t answer_kind, double seconds) {
  const prometheus::Labels outcome{{"outcome", OutcomeLabel(answer_kind)}};
  answers_->Add(outcome).Increment();
  // 0.1 ms .. 10 s: a query of a small database answers in well under a millisecond, a durable
  // enrolment waits for a sync, a checkpoint may hold changes back for seconds.
  static const prometheus::Histogram::BucketBoundaries kBuckets{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005,
                                                                0.01,   0.025,   0.05,   0.1,   0.25,   0.5,
                                                                1,      2.5,     5,      10};
  latency_->Add(outcome, kBuckets).Observe(seconds);
}

void MatcherMetrics::CountRejection(const std::string& reason) {
  rejections_->Add({{"reason", reason.empty() ? "other" : reason}}).Increment();
}

}  // namespace vpr::matcher
