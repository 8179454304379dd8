#include "extractor/extractor_metrics.h"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include "metrics/scraped_values.h"

namespace vpr::extractor {

namespace {

prometheus::Labels LabelsOf(const FrameInfo& input) {
  return {{"source", input.source}, {"role", ToString(input.role)}};
}

// The outcomes a frame of this role can have (Outcome in delivery_report.h); a map request is
// answered (whether it was also enrolled is in the answer).
std::vector<Outcome> OutcomesOf(Role role) {
  if (role == Role::kQuery || role == Role::kMap) return {Outcome::kAnswered, Outcome::kRejected, Outcome::kUnconfirmed, Outcome::kFailed};
  return {Outcome::kStored, Outcome::kDuplicate, Outcome::kRejected, Outcome::kUnconfirmed, Outcome::kFailed};
}

// 5 ms .. 10 s: a small network encodes a frame in tens of milliseconds per core, a large one on a
// loaded robot in seconds.
const prometheus::Histogram::BucketBoundaries& EncodeBuckets() {
  static const prometheus::Histogram::BucketBoundaries b{0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
  return b;
}
// 0.5 ms .. 60 s: a loopback matcher answers in milliseconds, a durable enrolment waits for a sync,
// a re-send after a lost sample takes --resend-after-ms (2 s) more.
const prometheus::Histogram::BucketBoundaries& AnswerBuckets() {
  static const prometheus::Histogram::BucketBoundaries b{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                         0.25,   0.5,   1,      2.5,   5,    10,    30,    60};
  return b;
}

}  // namespace

ExtractorMetrics::ExtractorMetrics(const MetricsOptions& options, const std::vector<FrameInfo>& inputs)
    : endpoint_(options), inputs_(inputs) {
  for (size_t i = 0; i < inputs_.size(); ++i) input_of_source_[inputs_[i].source] = i;
  prometheus::Registry& registry = endpoint_.registry();
  outcomes_ = &prometheus::BuildCounter()
                   .Name("vpr_extractor_frame_outcomes_total")
                   .Help("Frames whose fate is known, by input and outcome: stored, duplicate (stored before this "
                         "run), answered (queries), rejected (by the matcher), unconfirmed (no answer by the "
                         "deadline), failed (not sent: unreadable, not encodable, refused by a wire bound)")
                   .Register(registry);
  encode_ = &prometheus::BuildHistogram()
                 .Name("vpr_extractor_encode_seconds")
                 .Help("Time to encode one frame (decode, network, regions, VLAD; not its wait in the queue), by input")
                 .Register(registry);
  answer_ = &prometheus::BuildHistogram()
                 .Name("vpr_extractor_answer_seconds")
                 .Help("Time from a request's first send to the matcher's answer that resolved it (an enrolment: "
                       "stored in the journal), by input")
                 .Register(registry);
  // Every series from the start, at 0: increase() and alerts see the first event.
  for (const FrameInfo& input : inputs_) {
    const prometheus::Labels labels = LabelsOf(input);
    for (Outcome o : OutcomesOf(input.role)) {
      prometheus::Labels with = labels;
      with["outcome"] = ToString(o);
      outcomes_->Add(with);
    }
    encode_->Add(labels, EncodeBuckets());
    answer_->Add(labels, AnswerBuckets());
  }
}

ExtractorMetrics::~ExtractorMetrics() = default;

void ExtractorMetrics::Serve(const SourceStats& stats, const DeliveryWindow& window, int max_in_flight,
                             const FrameQueue& queue) {
  auto values = std::make_shared<ScrapedValues>();
  const std::vector<FrameInfo> inputs = inputs_;
  values->AddFamily(
      "vpr_extractor_frames_total",
      "Frames by input and stage, as in the log's counter line: received (from the input), dropped (live input, queue "
      "full), lost (DDS camera samples the middleware lost), failed (decode, encode or hand-over), encoded, published "
      "(handed to the delivery window)",
      prometheus::MetricType::Counter, [&stats, inputs] {
        std::vector<ScrapedSample> out;
        for (size_t i = 0; i < inputs.size(); ++i) {
          const CountersSnapshot c = stats.Snapshot(static_cast<int>(i));
          const std::pair<const char*, uint64_t> stages[] = {{"received", c.received}, {"dropped", c.dropped},
                                                              {"lost", c.lost},         {"failed", c.failed},
                                                              {"encoded", c.encoded},   {"published", c.published}};
          for (const auto& [stage, n] : stages)
            out.push_back({{{"source", inputs[i].source}, {"role", ToString(inputs[i].role)}, {"stage", stage}},
                           static_cast<double>(n)});
        }
        return out;
      });
  values->AddCounter("vpr_extractor_requests_sent_total", "Request samples written to the matcher, re-sends included",
                     [&window] { return static_cast<double>(window.sent()); });
  values->AddCounter("vpr_extractor_resends_total",
                     "Requests sent again (unanswered for --resend-after-ms while the matcher answered a probe)",
                     [&window] { return static_cast<double>(window.resent()); });
  values->AddGauge("vpr_extractor_in_flight", "Requests sent or waiting to be sent, not yet answered (the delivery window)",
                   [&window] { return static_cast<double>(window.in_flight()); });
  values->AddGauge("vpr_extractor_in_flight_limit", "--max-in-flight: the window's size; at it, the pipeline waits",
                   [max_in_flight] { return static_cast<double>(max_in_flight); });
  values->AddGauge("vpr_extractor_queue_frames", "Frames waiting for an encoding worker",
                   [&queue] { return static_cast<double>(queue.size()); });
  values->AddGauge("vpr_extractor_queue_capacity", "--queue: frames that may wait; beyond, a live input drops frames",
                   [&queue] { return static_cast<double>(queue.capacity()); });
  endpoint_.Add(std::move(values));
}

void ExtractorMetrics::ObserveEncoded(int input, double seconds) {
  encode_->Add(LabelsOf(inputs_.at(static_cast<size_t>(input))), EncodeBuckets()).Observe(seconds);
}

void ExtractorMetrics::CountOutcome(const FrameOutcome& outcome) {
  const auto it = input_of_source_.find(outcome.frame.source);
  if (it == input_of_source_.end()) return;  // not one of this run's inputs: cannot happen
  const prometheus::Labels labels = LabelsOf(inputs_[it->second]);
  // The latency first: a scrape that sees the outcome counted sees its latency too.
  if (outcome.seconds_to_answer > 0) answer_->Add(labels, AnswerBuckets()).Observe(outcome.seconds_to_answer);
  prometheus::Labels with = labels;
  with["outcome"] = ToString(outcome.outcome);
  outcomes_->Add(with).Increment();
}

}  // namespace vpr::extractor
