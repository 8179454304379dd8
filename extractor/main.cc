// vpr-extractor: images in (folders, video, cameras, ROS 2 image topics), Region-VLAD descriptors out
// on DDS for vpr-matcher. Exit code 0 on success, 1 on error, 2 on bad usage.
#include <csignal>
#include <cstdio>
#include <exception>

#include "extractor/extractor_service.h"
#include "util/check.h"
#include "util/flags.h"

namespace {

std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }

const char* kUsage =
    "usage: vpr-extractor --vocab FILE INPUT... [flags]\n"
    "  Encodes every image of its inputs and publishes the descriptors: enrolments on rt/vpr/enrolments,\n"
    "  queries on rt/vpr/queries (docs/dds.md, \"Topics\").\n"
    "inputs (repeatable; --source and --role apply to the input just before them):\n"
    "  --images DIR          image folder, in file-name order (frame = index)\n"
    "  --video FILE          video file (frame = frame index)\n"
    "  --camera-device N     local camera /dev/videoN (live: may drop, counted)\n"
    "  --dds-camera NAME     ROS 2 camera: rt/NAME/image_raw and rt/NAME/image_raw/compressed (live)\n"
    "  --source ID           source id of the input (default: folder name, file stem, camera name)\n"
    "  --role reference|query  enrol the frames or ask where they are (default reference)\n"
    "encoding:\n"
    "  --vocab FILE          vocabulary (required; it records the model, blob, N and q)\n"
    "  --model NAME|PATH     model spec (default: the vocabulary's model)\n"
    "  --norm global|intra   VLAD normalisation (default global); --power G (default 0.5)\n"
    "  --workers N           pipeline workers, one network each (default: all cores)\n"
    "  --queue N             frames waiting for a worker, at most (default 16)\n"
    "  --max-pixels N        a frame whose header says more than N pixels is refused before decoding,\n"
    "                        counted as failed (default 50000000)\n"
    "queries:\n"
    "  --top-k K             matches per query (default: the matcher's)\n"
    "  --include-source ID   match only these reference sources (repeatable)\n"
    "  --exclude-source ID   never match these sources (repeatable)\n"
    "  --exclude-recent-frames M   loop closure: never match the query's own source's last M frames\n"
    "  --exclude-recent-seconds S  ... nor its references younger than S seconds\n"
    "  --answers-csv FILE    wait for the answers to the queries and write them here\n"
    "DDS and run control:\n"
    "  --domain D            DDS domain id (default 0)\n"
    "  --dds-profiles FILE   Fast DDS XML profiles (default $VPR_DDS_PROFILES or deploy/dds/loopback.xml)\n"
    "  --dds-profile NAME    participant profile in that file (default loopback)\n"
    "  --security DIR        DDS-Security credentials folder (default $VPR_DDS_SECURITY; docs/security.md)\n"
    "  --wait-matcher-ms MS  folder/video input: wait this long for a matcher, else fail (default 10000)\n"
    "  --finish-timeout-ms MS  at the end: wait this long for the matcher's answers (default 30000)\n"
    "  --stats-interval-ms MS  period of the counters log line, 0 = off (default 10000)\n"
    "  --exit-when-done      folder/video input: exit once every frame is answered; exit 0 only when\n"
    "                        every frame was stored (queries: answered), else 1\n"
    "delivery (every enrolment is confirmed by the matcher's own answer, docs/dds.md):\n"
    "  --max-in-flight N     requests held until answered, at most; the pipeline waits (default 128)\n"
    "  --resend-after-ms MS  unanswered this long while a matcher answers: sent again (default 2000)\n"
    "  --allow-duplicates    store frames even if an earlier run stored the same source and frame\n"
    "  --not-stored FILE     write the frames not stored or answered here (CSV) instead of listing them\n";

vpr::extractor::ExtractorOptions ParseOptions(int argc, char** argv) {
  const std::set<std::string> boolean = {"help", "exit-when-done", "allow-duplicates"};
  const vpr::Flags flags(argc, argv, 1, boolean);
  flags.AllowOnly({"help", "vocab", "model", "norm", "power", "images", "video", "camera-device", "dds-camera",
                   "source", "role", "domain", "dds-profiles", "dds-profile", "security", "workers", "queue",
                   "max-pixels", "top-k",
                   "include-source", "exclude-source", "exclude-recent-frames", "exclude-recent-seconds", "answers-csv", "wait-matcher-ms", "finish-timeout-ms",
                   "stats-interval-ms", "exit-when-done", "max-in-flight", "resend-after-ms", "allow-duplicates",
                   "not-stored"});
  VPR_CHECK(flags.positional().empty(), "unexpected argument '", flags.positional().front(), "' (see --help)");
  vpr::extractor::ExtractorOptions o;
  o.vocab = flags.Required("vocab");
  o.model = flags.String("model", o.model);
  o.vlad.normalization = vpr::ParseNormalization(flags.String("norm", vpr::ToString(o.vlad.normalization)));
  o.vlad.power = static_cast<float>(flags.Double("power", o.vlad.power));
  o.inputs = vpr::extractor::ParseInputFlags(argc, argv, 1, boolean);
  o.dds.domain = flags.Int("domain", o.dds.domain);
  o.dds.profiles_file = flags.String("dds-profiles", o.dds.profiles_file);
  o.dds.profile = flags.String("dds-profile", o.dds.profile);
  o.dds.security_dir = flags.String("security", o.dds.security_dir);
  o.workers = flags.Int("workers", o.workers);
  o.queue = flags.Int("queue", o.queue);
  o.max_pixels = flags.Int("max-pixels", o.max_pixels);
  o.top_k = flags.Int("top-k", o.top_k);
  o.include_sources = flags.All("include-source");
  o.exclude_sources = flags.All("exclude-source");
  o.exclude_recent_frames = flags.Int("exclude-recent-frames", 0);
  o.exclude_recent_seconds = flags.Double("exclude-recent-seconds", 0.0);
  o.answers_csv = flags.String("answers-csv", o.answers_csv);
  o.wait_matcher_ms = flags.Int("wait-matcher-ms", o.wait_matcher_ms);
  o.finish_timeout_ms = flags.Int("finish-timeout-ms", o.finish_timeout_ms);
  o.stats_interval_ms = flags.Int("stats-interval-ms", o.stats_interval_ms);
  o.exit_when_done = flags.Bool("exit-when-done");
  // Delivery flags (one block: ported to CLI11 as a group).
  o.max_in_flight = flags.Int("max-in-flight", o.max_in_flight);
  o.resend_after_ms = flags.Int("resend-after-ms", o.resend_after_ms);
  o.allow_duplicates = flags.Bool("allow-duplicates");
  o.not_stored_file = flags.String("not-stored", o.not_stored_file);
  o.Check();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
  }
  vpr::extractor::ExtractorOptions options;
  try {
    options = ParseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr-extractor: error: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    vpr::extractor::ExtractorService service(std::move(options));
    return service.run(&g_interrupted);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr-extractor: error: %s\n", e.what());
    return 1;
  }
}
