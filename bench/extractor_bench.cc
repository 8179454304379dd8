// vpr_bench_extractor: images/s of vpr-extractor's pipeline (folder input -> worker pool -> descriptors
// published over loopback DDS and received by a subscriber in this process) against the bare
// in-process pipeline vpr::EncodeImages on the same images, threads and vocabulary. Target: the
// service reaches >= 0.9x the bare pipeline on 2 cores.
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "bench_setup.h"
#include "bench_stats.h"
#include "dds/decode_guard.h"
#include "dds/dds_flags.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "extractor/extractor_service.h"
#include "io/image_folder.h"
#include "io/vocabulary_file.h"
#include "pipeline/encoder_flags.h"
#include "pipeline/traverse_encoder.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;

// What the benchmark is told.
struct ExtractorBenchSettings {
  std::string images;           // --images DIR; empty = Gardens Point day_left
  int frames = 200;             // --frames N: first N images only
  int workers = 2;              // --workers N: encoding workers of both
  int repeats = 2;              // --repeats R: runs of each, alternating; the best is reported
  VocabularySource vocabulary;  // --vocab FILE (else trained from --train-images), --words, --iterations
  dds::DdsOptions dds{static_cast<int>(getpid() % 200) + 20, "",
                      "loopback"};  // --domain (default: from the pid), profiles
};

void Bind(CLI::App& app, ExtractorBenchSettings* s) {
  app.add_option("--images", s->images, "traverse (default $VPR_SHARED_DIR/datasets/gardens_point_walking/day_left)")
      ->type_name("DIR")
      ->check(InputFolder());
  app.add_option("--frames", s->frames, "first N images only")->type_name("N")->check(InRange(1, 1000000));
  AddEncoderFlags(app, {nullptr, nullptr, nullptr, &s->workers}, false);
  app.add_option("--repeats", s->repeats, "runs of each, alternating; the best is reported")
      ->type_name("R")
      ->check(InRange(1, 1000));
  AddVocabularySourceFlags(app, &s->vocabulary);
  dds::AddDdsFlags(app, &s->dds);
}

// Counts the descriptors arriving on rt/vpr/enrolments, noting when the first and last came, and
// answers like a matcher that stores everything (the handshake's pings ANSWER_DONE, each enrolment
// ANSWER_ENROLLED): the extractor counts a frame as delivered only on the matcher's answer.
class ArrivalCounter : public fdds::DataReaderListener {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ArrivalCounter(const dds::DdsOptions& dds) : participant_(dds, "bench-sink") {
    const dds::TopicNames topics = dds::Topics(dds.topic_namespace);
    fdds::Topic* a = participant_.GetTopic(topics.answers, dds::WriterType<vpr_msgs::msg::Answer>());
    answer_writer_ = participant_.CreateWriter(a, dds::ReliableWriterQos());
    fdds::Topic* t = participant_.GetTopic(topics.enrolments, dds::ReaderType<vpr_msgs::msg::Descriptor>());
    reader_ = participant_.CreateReader(t, dds::ReliableReaderQos(dds::kEnrolmentReaderSamples), this);
  }
  ~ArrivalCounter() override {
    reader_->set_listener(nullptr);
    {
      std::lock_guard<std::mutex> lock(answers_mutex_);
      stopping_ = true;
    }
    answers_cv_.notify_all();
    answerer_.join();
  }
  void Reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ = 0;
  }
  void on_data_available(fdds::DataReader* reader) override {
    vpr_msgs::msg::Descriptor d;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      vpr_msgs::msg::Answer answer;
      answer.client_id(d.client_id());
      answer.sequence_number(d.sequence_number());
      answer.source(d.source());
      answer.frame(d.frame());
      const bool ping = d.kind() == vpr_msgs::msg::KIND_PING;
      // A map request (--role map): answered as a new place, enrolled.
      const bool map = d.kind() == vpr_msgs::msg::KIND_MAP;
      answer.kind(ping ? vpr_msgs::msg::ANSWER_DONE : map ? vpr_msgs::msg::ANSWER_MAPPED : vpr_msgs::msg::ANSWER_ENROLLED);
      if (!ping) answer.reference_id(d.sequence_number());
      answer.enrolled(map);
      {
        // Written on a thread of its own, as the matcher does: a reliable write may wait for
        // acknowledgements, which this (the participant's receive) thread would then never process.
        std::lock_guard<std::mutex> lock(answers_mutex_);
        answers_.push_back(std::move(answer));
      }
      answers_cv_.notify_one();
      if (ping) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (count_++ == 0) first_ = Clock::now();
      last_ = Clock::now();
    }
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  double FirstToLastMs() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::chrono::duration<double, std::milli>(last_ - first_).count();
  }

 private:
  void AnswerLoop() {
    std::unique_lock<std::mutex> lock(answers_mutex_);
    while (true) {
      answers_cv_.wait(lock, [&] { return stopping_ || !answers_.empty(); });
      if (answers_.empty()) return;  // stopping, nothing left
      vpr_msgs::msg::Answer answer = std::move(answers_.front());
      answers_.pop_front();
      lock.unlock();
      answer_writer_->write(&answer);
      lock.lock();
    }
  }

  dds::Participant participant_;
  fdds::DataReader* reader_ = nullptr;
  fdds::DataWriter* answer_writer_ = nullptr;
  std::mutex answers_mutex_;
  std::condition_variable answers_cv_;
  std::deque<vpr_msgs::msg::Answer> answers_;
  bool stopping_ = false;
  std::thread answerer_{&ArrivalCounter::AnswerLoop, this};
  std::mutex mutex_;
  size_t count_ = 0;
  Clock::time_point first_, last_;
};

struct ServiceTiming {
  double construct_ms = 0, run_ms = 0, first_to_last_ms = 0;
  size_t received = 0;
};

ServiceTiming RunService(const std::string& vocab_file, const std::string& images, int workers,
                         const dds::DdsOptions& dds, ArrivalCounter& sink, extractor::Role role) {
  extractor::ExtractorOptions o;
  o.vocab = vocab_file;
  extractor::InputOptions in;
  in.location = images;
  in.role = role;
  o.inputs = {in};
  o.dds = dds;
  o.workers = workers;
  o.stats_interval_ms = 0;
  o.exit_when_done = true;
  sink.Reset();
  ServiceTiming t;
  Stopwatch clock;
  extractor::ExtractorService service(o);
  t.construct_ms = clock.ElapsedMs();
  clock.Restart();
  VPR_CHECK(service.run() == 0, "the extractor run did not finish cleanly");
  t.run_ms = clock.ElapsedMs();
  t.received = sink.count();
  t.first_to_last_ms = sink.FirstToLastMs();
  return t;
}

int Run(const ExtractorBenchSettings& settings) {
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  const std::string dir = settings.images.empty() ? GardensPointDir("day_left") : settings.images;
  VocabularySource source = settings.vocabulary;
  if (source.train_images.empty()) source.train_images = GardensPointDir("day_right");
  std::vector<std::string> dirs{dir};
  if (source.file.empty()) dirs.push_back(source.train_images);
  const std::string missing = MissingSharedData(spec, dirs);
  if (!missing.empty()) {
    std::printf("vpr_bench_extractor: skipped: %s (shared data absent; set VPR_SHARED_DIR)\n", missing.c_str());
    return 0;
  }
  const int frames = settings.frames, workers = settings.workers, repeats = settings.repeats;

  const RegionOptions regions{200, 1.f};
  std::string how;
  Vocabulary vocabulary = PrepareVocabulary(spec, spec.default_blob, regions, source, &how);
  // The service reads its vocabulary from a file; the images are the first `frames` of the folder.
  const std::string tmp = (std::filesystem::temp_directory_path() / ("vpr_bench_extractor_" + std::to_string(getpid())))
                              .string();
  std::filesystem::create_directories(tmp + "/images");
  const std::string vocab_file = tmp + "/bench.vocab";
  WriteVocabulary(vocab_file, vocabulary);
  std::vector<std::string> images = ListImages(dir);
  if (static_cast<int>(images.size()) > frames) images.resize(frames);
  for (const auto& p : images)
    std::filesystem::create_symlink(p, tmp + "/images/" + std::filesystem::path(p).filename().string());

  const PlaceEncoder encoder(vocabulary, regions, VladOptions{});
  TraverseOptions traverse;
  traverse.threads = workers;
  traverse.show_progress = false;
  double best_bare = 1e300;
  ServiceTiming best, best_map;
  best.construct_ms = best.run_ms = best_map.construct_ms = best_map.run_ms = 1e300;
  for (int r = 0; r < repeats; ++r) {
    // bare, reference, bare, map: each service run after a bare one, as the rows were first measured.
    for (const extractor::Role role : {extractor::Role::kMap, extractor::Role::kReference}) {
      // A fresh fake matcher each run: one that had answered an earlier run's (gone) client stopped
      // answering the next handshake after a few runs (not understood; vpr-matcher is not affected:
      // integration tests run extractors one after another against one matcher). Made before the bare
      // run, so that its discovery is over when the service starts.
      ArrivalCounter sink(settings.dds);
      Stopwatch clock;
      // The same work the service does per frame: the descriptor and the region signature that
      // re-ranking needs (1.4-1.8 ms an image, docs/results.md), so the ratio is the service's own cost.
      std::vector<RegionSignature> signatures;
      EncodeImages(spec, spec.default_blob, images, encoder, traverse, nullptr, &signatures);
      best_bare = std::min(best_bare, clock.ElapsedMs());
      const ServiceTiming t = RunService(vocab_file, tmp + "/images", workers, settings.dds, sink, role);
      VPR_CHECK(t.received == images.size(), "the subscriber received ", t.received, " of ", images.size(),
                " descriptors");
      ServiceTiming& b = role == extractor::Role::kMap ? best_map : best;
      if (t.construct_ms + t.run_ms < b.construct_ms + b.run_ms) b = t;
    }
  }
  std::filesystem::remove_all(tmp);

  const double n = static_cast<double>(images.size());
  const double bare = n / (best_bare / 1000), service = n / ((best.construct_ms + best.run_ms) / 1000);
  std::printf("\nvpr_bench_extractor: %zu images of %s, %d workers, vocabulary %s, best of %d\n", images.size(),
              dir.c_str(), workers, how.c_str(), repeats);
  std::printf("  %-52s %8.1f ms  %6.2f images/s\n", "EncodeImages (bare pipeline, networks loaded inside)", best_bare,
              bare);
  std::printf("  %-52s %8.1f ms  %6.2f images/s  %.3fx\n", "extractor service (construct + run, DDS to a subscriber)",
              best.construct_ms + best.run_ms, service, service / bare);
  std::printf("  %-52s %8.1f ms\n", "  of which construct (vocabulary, networks, DDS)", best.construct_ms);
  std::printf("  %-52s %8.1f ms  %6.2f images/s\n", "  first to last descriptor at the subscriber",
              best.first_to_last_ms, (n - 1) / (best.first_to_last_ms / 1000));
  const double map = n / ((best_map.construct_ms + best_map.run_ms) / 1000);
  std::printf("  %-52s %8.1f ms  %6.2f images/s  %.3fx\n", "extractor service, --role map (query + enrol each)",
              best_map.construct_ms + best_map.run_ms, map, map / bare);
  std::printf("target: service >= 0.9x bare: %s\n", service >= 0.9 * bare ? "met" : "NOT met");
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"images/s of the extractor service against vpr::EncodeImages, same images, workers, vocabulary.",
               "vpr_bench_extractor"};
  vpr::SetUpCommandLine(app);
  vpr::bench::ExtractorBenchSettings settings;
  vpr::bench::Bind(app, &settings);
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Run(settings); });
}
