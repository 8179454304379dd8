// vpr_bench_security: what DDS-Security costs on loopback, per governance choice (docs/security.md).
//
// What: for each protection (the governance's rtps / metadata / data protection kinds; "unsecured" is
// no DDS-Security at all) and each transport (loopback_udp, loopback_shm of
// deploy/dds/loopback_single_transport.xml), one pair of vpr::dds::Participants in this process: a
// "mapper" and a "matcher", with credentials made by deploy/security/make_credentials.sh at start (one
// deployment per protection). Over the wire-v2 topics they are granted:
//  1. Round trip: the mapper writes a ~40 KB Descriptor (--words x --dim floats, like the service's
//     descriptors) on rt/vpr/queries; the matcher's listener answers it at once with an Answer on
//     rt/vpr/answers; timed from write to the answer's arrival, one at a time (--round-trips per round).
//  2. Throughput: the mapper writes --samples descriptors back to back on rt/vpr/enrolments; timed
//     from the first write until the matcher has read the last (samples/s).
// Every endpoint is RELIABLE, KEEP_ALL (idl/dds/qos.h, as the services). Fast DDS's intra-process
// delivery is turned off: unsecured participants of one process would otherwise hand samples over in
// memory (secured ones never do), so the baseline goes through the transport like two processes'. The rounds (--rounds)
// interleave every pair, so a load change on the machine hits all of them alike; the table gives the
// median over rounds of each round's median round trip and of each round's throughput, and their
// ratios to the unsecured pair of the same transport (targets: round trip <= 1.5x, throughput
// >= 0.65x). "cpu us/smp" is the process's CPU time (both participants, all threads) per sample of the
// throughput runs: what a sample costs, whatever else the machine runs (the wall-clock columns move with
// the load). "setup" is creation to every endpoint matched (discovery and, secured, the handshake).
// /proc/loadavg is printed: on a 2-core machine anything else running skews the numbers.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>

#include "bench_credentials.h"
#include "bench_domain.h"
#include "bench_stats.h"
#include "dds/decode_guard.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "dds/wire_version.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"
#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace vpr::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using Millis = std::chrono::milliseconds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr Millis kTimeout{20000};

// What the benchmark is told.
struct SecurityBenchSettings {
  int rounds = 5;          // --rounds N: interleaved rounds
  int round_trips = 200;   // --round-trips N: round trips timed per pair and round
  int samples = 500;       // --samples N: descriptors per throughput run
  int words = 26;          // --words W: descriptor size W x K floats
  int dim = 384;           // --dim K
  // --protections LIST: the governance choices timed (bench_credentials.h's names)
  std::vector<std::string> protections = {"unsecured", "sign", "payload", "rtps", "shipped", "full"};
  std::vector<std::string> transports = {"udp", "shm"};  // --transports LIST
};

void Bind(CLI::App& app, SecurityBenchSettings* s) {
  app.add_option("--rounds", s->rounds, "interleaved rounds")->type_name("N")->check(InRange(1, 1000));
  app.add_option("--round-trips", s->round_trips, "round trips timed per pair and round")
      ->type_name("N")
      ->check(InRange(1, 1000000));
  app.add_option("--samples", s->samples, "descriptors per throughput run")
      ->type_name("N")
      ->check(InRange(1, 10000000));
  app.add_option("--words", s->words, "descriptor size: W x K floats (26 x 384 = 40 KB)")
      ->type_name("W")
      ->check(InRange(1, 100000));
  app.add_option("--dim", s->dim, "K of the descriptor size")->type_name("K")->check(InRange(1, 100000));
  const std::vector<std::string> names = KnownGovernanceNames();
  std::string listed;
  for (const std::string& name : names) listed += (listed.empty() ? "" : ", ") + name;
  app.add_option("--protections", s->protections,
                 "comma list of: " + listed +
                     " (shipped: make_credentials.sh's defaults); must include unsecured, the ratios' baseline")
      ->type_name("LIST")
      ->delimiter(',')
      ->check(OneOf(names));
  app.add_option("--transports", s->transports, "comma list of: udp, shm")
      ->type_name("LIST")
      ->delimiter(',')
      ->check(OneOf({"udp", "shm"}));
  app.final_callback([s] {
    VPR_CHECK(std::find(s->protections.begin(), s->protections.end(), "unsecured") != s->protections.end(),
              "--protections must include 'unsecured' (the ratios' baseline)");
  });
}

// Waits for a count to reach a target; the listeners raise it from Fast DDS's threads.
class Counter {
 public:
  void Add(uint64_t n = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ += n;
    cv_.notify_all();
  }
  void Set(uint64_t v) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = v;
    cv_.notify_all();
  }
  bool WaitAtLeast(uint64_t target, Millis timeout = kTimeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return value_ >= target; });
  }
  uint64_t value() {
    std::lock_guard<std::mutex> lock(mutex_);
    return value_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t value_ = 0;
};

// Counts matches of a writer or reader.
class MatchCounter : public fdds::DataWriterListener, public fdds::DataReaderListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched.Set(static_cast<uint64_t>(std::max(0, s.current_count)));
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    matched.Set(static_cast<uint64_t>(std::max(0, s.current_count)));
  }
  Counter matched;
};

// The matcher's side: answers every query at once, counts enrolments.
class Responder : public MatchCounter {
 public:
  explicit Responder(fdds::DataWriter** answers) : answers_(answers) {}
  void on_data_available(fdds::DataReader* reader) override {
    vpr_msgs::msg::Descriptor d;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (d.kind() == vpr_msgs::msg::KIND_QUERY) {
        vpr_msgs::msg::Answer a;
        a.wire_version(dds::kWireVersion);
        a.client_id(d.client_id());
        a.sequence_number(d.sequence_number());
        (*answers_)->write(&a);
      } else {
        received.Add();
      }
    }
  }
  Counter received;

 private:
  fdds::DataWriter** answers_;
};

// The mapper's answer reader: the sequence number of the latest answer.
class AnswerReader : public MatchCounter {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    vpr_msgs::msg::Answer a;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) latest.Set(a.sequence_number());
  }
  Counter latest;
};

struct Results {
  std::vector<double> round_trip_ms;  // per round: that round's median
  std::vector<double> per_second;     // per round
  std::vector<double> cpu_us_per_sample;  // per round: process CPU time of the throughput run / samples
  double setup_ms = 0;
};

// CPU time of the whole process (both participants of a pair, every thread), in microseconds.
double ProcessCpuUs() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

class Pair {
 public:
  Pair(const std::string& transport, const Governance& protection, const std::string& credentials, int words, int dim)
      : transport_(transport), protection_(protection), responder_(&answer_writer_) {
    const int domain = ClaimDomain();
    auto options = [&](const std::string& who) {
      dds::DdsOptions o;
      o.domain = domain;
      o.profiles_file = std::string(VPR_DEPLOY_DDS_DIR) + "/loopback_single_transport.xml";
      o.profile = "loopback_" + transport;
      o.security_dir = !protection.secured ? "none" : credentials + "/participants/" + who;
      return o;
    };
    Stopwatch setup;
    matcher_ = std::make_unique<dds::Participant>(options("bench-matcher"), "bench-security-matcher");
    mapper_ = std::make_unique<dds::Participant>(options("bench-mapper"), "bench-security-mapper");
    // Each side registers the type support the services do: a reader's where it reads (dds/decode_guard.h).
    const dds::TopicNames topics = dds::Topics();
    using vpr_msgs::msg::Answer;
    using vpr_msgs::msg::Descriptor;
    answer_writer_ = matcher_->CreateWriter(matcher_->GetTopic(topics.answers, dds::WriterType<Answer>()),
                                            dds::ReliableWriterQos(), &answer_writer_matched_);
    matcher_->CreateReader(matcher_->GetTopic(topics.queries, dds::ReaderType<Descriptor>()),
                           dds::ReliableReaderQos(dds::kQueryReaderSamples), &responder_);
    matcher_->CreateReader(matcher_->GetTopic(topics.enrolments, dds::ReaderType<Descriptor>()),
                           dds::ReliableReaderQos(dds::kEnrolmentReaderSamples), &responder_);
    queries_ = mapper_->CreateWriter(mapper_->GetTopic(topics.queries, dds::WriterType<Descriptor>()),
                                     dds::ReliableWriterQos(), &queries_matched_);
    enrolments_ = mapper_->CreateWriter(mapper_->GetTopic(topics.enrolments, dds::WriterType<Descriptor>()),
                                        dds::ReliableWriterQos(), &enrolments_matched_);
    answers_ = mapper_->CreateReader(mapper_->GetTopic(topics.answers, dds::ReaderType<Answer>()),
                                     dds::ReliableReaderQos(dds::kAnswerReaderSamples), &answer_reader_);
    for (MatchCounter* m : {&answer_writer_matched_, &queries_matched_, &enrolments_matched_,
                            static_cast<MatchCounter*>(&answer_reader_)})
      VPR_CHECK(m->matched.WaitAtLeast(1), "bench pair ", Label(), ": endpoints did not match within ",
                kTimeout.count(), " ms");
    results.setup_ms = setup.ElapsedMs();

    std::mt19937 rng(7);
    std::normal_distribution<float> value(0.0f, 1.0f);
    descriptor_.wire_version(dds::kWireVersion);
    descriptor_.client_id("bench-mapper");
    descriptor_.vocabulary_id("0badc0de");
    descriptor_.num_words(static_cast<uint32_t>(words * 4));
    descriptor_.dim(static_cast<uint32_t>(dim));
    std::vector<int32_t> ids(words);
    for (int i = 0; i < words; ++i) ids[i] = 4 * i;
    descriptor_.words(ids);
    std::vector<float> values(static_cast<size_t>(words) * dim);
    for (float& v : values) v = value(rng);
    descriptor_.values(values);
  }

  ~Pair() {
    // Listeners first: nothing calls into them while the participants go.
    for (fdds::DataWriter* w : {answer_writer_, queries_, enrolments_}) w->set_listener(nullptr);
    answers_->set_listener(nullptr);
  }

  std::string Label() const { return transport_ + " " + protection_.name; }
  size_t SampleBytes() const { return descriptor_.values().size() * sizeof(float) + descriptor_.words().size() * 4; }

  void MeasureRoundTrips(int n, int warmup) {
    std::vector<double> ms;
    descriptor_.kind(vpr_msgs::msg::KIND_QUERY);
    for (int i = 0; i < warmup + n; ++i) {
      descriptor_.sequence_number(++sequence_);
      Stopwatch watch;
      VPR_CHECK(queries_->write(&descriptor_), "bench pair ", Label(), ": query write failed");
      VPR_CHECK(answer_reader_.latest.WaitAtLeast(sequence_), "bench pair ", Label(), ": no answer to query ",
                sequence_);
      if (i >= warmup) ms.push_back(watch.ElapsedMs());
    }
    results.round_trip_ms.push_back(Summarize(ms).median);
  }

  void MeasureThroughput(int n) {
    descriptor_.kind(vpr_msgs::msg::KIND_ENROL);
    const uint64_t target = responder_.received.value() + static_cast<uint64_t>(n);
    const double cpu_start = ProcessCpuUs();
    Stopwatch watch;
    for (int i = 0; i < n; ++i) {
      descriptor_.sequence_number(++sequence_);
      VPR_CHECK(enrolments_->write(&descriptor_), "bench pair ", Label(), ": enrolment write failed");
    }
    VPR_CHECK(responder_.received.WaitAtLeast(target, Millis(120000)), "bench pair ", Label(), ": only ",
              responder_.received.value(), " of ", target, " enrolments arrived");
    results.per_second.push_back(n / (watch.ElapsedMs() / 1e3));
    results.cpu_us_per_sample.push_back((ProcessCpuUs() - cpu_start) / n);
  }

  Results results;
  const std::string transport_;
  const Governance protection_;

 private:
  std::unique_ptr<dds::Participant> matcher_, mapper_;
  fdds::DataWriter* answer_writer_ = nullptr;
  fdds::DataWriter* queries_ = nullptr;
  fdds::DataWriter* enrolments_ = nullptr;
  fdds::DataReader* answers_ = nullptr;
  MatchCounter answer_writer_matched_, queries_matched_, enrolments_matched_;
  Responder responder_;
  AnswerReader answer_reader_;
  vpr_msgs::msg::Descriptor descriptor_;
  uint64_t sequence_ = 0;
};

double Median(std::vector<double> v) { return Summarize(std::move(v)).median; }

int Run(const SecurityBenchSettings& settings) {
  const int rounds = settings.rounds, round_trips = settings.round_trips;
  const int samples = settings.samples, words = settings.words, dim = settings.dim;
  std::vector<Governance> protections;
  for (const std::string& name : settings.protections) protections.push_back(FindGovernance(name));
  const std::vector<std::string>& transports = settings.transports;
  if (!HaveOpenssl()) {
    std::printf("vpr_bench_security: skipped (openssl not found; Debian: openssl)\n");
    return 0;
  }

  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

  const fs::path work = fs::temp_directory_path() / ("vpr_bench_security_" + std::to_string(::getpid()));
  fs::create_directories(work);
  std::vector<std::unique_ptr<Pair>> pairs;
  try {
    for (const Governance& p : protections)
      if (p.secured) MakeCredentials(p, (work / p.name).string(), {"bench-matcher:matcher", "bench-mapper:mapper"});
    for (const std::string& t : transports)
      for (const Governance& p : protections)
        pairs.push_back(std::make_unique<Pair>(t, p, (work / p.name).string(), words, dim));
    std::printf("vpr_bench_security: %zu-byte descriptors (%d words x %d floats), RELIABLE KEEP_ALL, two participants in "
                "one process per pair; %d rounds x (%d round trips + %d samples); loadavg %s\n",
                pairs.front()->SampleBytes(), words, dim, rounds, round_trips, samples, LoadAverage().c_str());
    for (int r = 0; r < rounds; ++r) {
      for (auto& pair : pairs) {
        pair->MeasureRoundTrips(round_trips, r == 0 ? 20 : 0);
        pair->MeasureThroughput(samples);
      }
    }
  } catch (...) {
    pairs.clear();
    fs::remove_all(work);
    throw;
  }

  std::printf("%-9s %-19s %-48s %9s %12s %8s %11s %8s %8s %12s %8s\n", "transport", "protection",
              "rtps/metadata/data", "setup ms", "rtt p50 ms", "rtt x", "samples/s", "thr x", "MB/s", "cpu us/smp",
              "cpu x");
  for (const auto& pair : pairs) {
    const Pair* base = nullptr;
    for (const auto& p : pairs)
      if (p->transport_ == pair->transport_ && !p->protection_.secured) base = p.get();
    const double rtt = Median(pair->results.round_trip_ms), thr = Median(pair->results.per_second);
    const double rtt_x = rtt / Median(base->results.round_trip_ms), thr_x = thr / Median(base->results.per_second);
    const double cpu = Median(pair->results.cpu_us_per_sample), cpu_x = cpu / Median(base->results.cpu_us_per_sample);
    const bool met = rtt_x <= 1.5 && thr_x >= 0.65;
    const std::string kinds = pair->protection_.Describe();
    std::printf("%-9s %-19s %-48s %9.0f %12.3f %8.2f %11.0f %8.2f %8.1f %12.1f %8.2f%s\n", pair->transport_.c_str(),
                pair->protection_.name.c_str(), kinds.c_str(), pair->results.setup_ms, rtt, rtt_x, thr, thr_x,
                thr * static_cast<double>(pair->SampleBytes()) / 1e6, cpu, cpu_x,
                !pair->protection_.secured ? "" : (met ? "  ok" : "  MISSED (target rtt <= 1.5x, thr >= 0.65x)"));
  }
  std::printf("loadavg at the end %s\n", LoadAverage().c_str());
  pairs.clear();
  fs::remove_all(work);
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"DDS-Security cost on loopback per governance protection: round trip and throughput of ~40 KB "
               "samples.",
               "vpr_bench_security"};
  vpr::SetUpCommandLine(app);
  vpr::bench::SecurityBenchSettings settings;
  vpr::bench::Bind(app, &settings);
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Run(settings); });
}
