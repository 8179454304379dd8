#include "extractor/extractor_flags.h"

#include <memory>

#include "dds/dds_flags.h"
#include "metrics/metrics_flags.h"
#include "pipeline/encoder_flags.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::extractor {

namespace {

// The flags of the ordered input groups.
const std::vector<std::string> kInputFlagNames = {"images", "video",     "camera-device", "dds-camera", "dds-topic",
                                                  "source", "role",      "transport",     "max-rate"};

// A folder or video that is not there is a usage error, like a bad flag (also for config-file inputs,
// which CLI11's checks do not see).
void CheckInputExists(const InputOptions& in) {
  std::string value = in.location;
  std::string error;
  if (in.kind == InputKind::kImageFolder) error = InputFolder()(value);
  if (in.kind == InputKind::kVideoFile) error = InputFile()(value);
  if (!error.empty()) throw UsageError("--" + FlagName(in.kind) + ": " + error);
}

}  // namespace

void AddExtractorFlags(CLI::App& app, ExtractorOptions* o) {
  // The inputs: bound to placeholders (kept alive by the final callback), read back in order by
  // ValuesInOrder once parsed.
  auto given = std::make_shared<std::vector<std::vector<std::string>>>(kInputFlagNames.size());
  const char* help[] = {
      "image folder, in file-name order (frame = index)",
      "video file (frame = frame index)",
      "local camera /dev/videoN (live: may drop frames, counted)",
      "ROS 2 camera NAME (e.g. /front): /NAME/image_raw, or /NAME/image_raw/compressed with --transport "
      "compressed (live)",
      "ROS 2 image topic, any name (e.g. /zed/left/image_rect_color): sensor_msgs/Image, or CompressedImage with "
      "--transport compressed (live)",
      "source id of the input just before (default: folder name, file stem, camera<N>, camera name or topic without "
      "the leading '/')",
      "reference (enrol the frames, default for folders and videos), query (ask where they are) or map "
      "(ask, then enrol: map while localising), for the input just before; a live camera must say",
      "DDS input just before: read raw (sensor_msgs/Image, default) or compressed (CompressedImage) images",
      "DDS input just before: keep at most HZ frames a second by header stamp, skip the rest undecoded (0 = all)"};
  const char* type[] = {"DIR", "FILE", "N", "NAME", "TOPIC", "ID", "reference|query|map", "raw|compressed", "HZ"};
  for (size_t i = 0; i < kInputFlagNames.size(); ++i) {
    app.add_option("--" + kInputFlagNames[i], (*given)[i], help[i])
        ->type_name(type[i])
        ->allow_extra_args(false)
        ->group("Inputs (repeatable, in order)");
  }
  KeepInOrder(app, kInputFlagNames);

  AddEncoderFlags(app, {&o->vocab, &o->model, &o->vlad, &o->workers, &o->max_pixels}, true);
  app.add_option("--queue", o->queue, "frames waiting for a worker, at most")->type_name("N")->group("Encoding");

  const std::string queries = "Queries (inputs with --role query)";
  app.add_option("--top-k", o->top_k, "matches per query; 0 = the matcher's --top-k")->type_name("K")->group(queries);
  app.add_option("--include-source", o->include_sources, "match only references of this source")
      ->type_name("ID")
      ->allow_extra_args(false)
      ->group(queries);
  app.add_option("--exclude-source", o->exclude_sources, "never match references of this source")
      ->type_name("ID")
      ->allow_extra_args(false)
      ->group(queries);
  app.add_option("--exclude-recent-frames", o->exclude_recent_frames,
                 "loop closure: never match the query's own source's last M frames")
      ->type_name("M")
      ->group(queries);
  app.add_option("--exclude-recent-seconds", o->exclude_recent_seconds, "... nor its references younger than S seconds")
      ->type_name("S")
      ->group(queries);
  app.add_option("--answers-csv", o->answers_csv, "wait for the answers to the queries and write them here")
      ->type_name("FILE")
      ->check(OutputFile())
      ->group(queries);

  dds::AddDdsFlags(app, &o->dds);
  const std::string run = "Run control";
  app.add_option("--wait-matcher-ms", o->wait_matcher_ms, "folder/video input: wait this long for a matcher, else fail")
      ->type_name("MS")
      ->group(run);
  app.add_option("--finish-timeout-ms", o->finish_timeout_ms, "at the end: wait this long for the matcher's answers")
      ->type_name("MS")
      ->group(run);
  app.add_option("--stats-interval-ms", o->stats_interval_ms, "period of the counters log line; 0 = off")
      ->type_name("MS")
      ->group(run);
  app.add_option("--status-period-ms", o->status_period_ms,
                 "period of the extractor status on rt/vpr/extractor_status (vpr status); 0 = none")
      ->type_name("MS")
      ->group(run);
  app.add_flag("--exit-when-done", o->exit_when_done,
               "folder/video input: exit once every frame is answered; exit 0 only when every frame was "
               "stored (queries: answered), else 1")
      ->group(run);

  const std::string delivery = "Delivery (every enrolment is confirmed by the matcher's own answer, docs/dds.md)";
  app.add_option("--max-in-flight", o->max_in_flight, "requests held until answered, at most; the pipeline waits")
      ->type_name("N")
      ->group(delivery);
  app.add_option("--resend-after-ms", o->resend_after_ms, "unanswered this long while a matcher answers: sent again")
      ->type_name("MS")
      ->group(delivery);
  app.add_flag("--allow-duplicates", o->allow_duplicates,
               "store frames even if an earlier run stored the same source and frame")
      ->group(delivery);
  app.add_option_function<std::string>(
         "--enrol", [o](const std::string& v) { o->enrol_new_only = v == "new-only"; },
         "map inputs: enrol every frame (all, default) or only those at places the map does not know (new-only)")
      ->type_name("all|new-only")
      ->check(CLI::IsMember({"all", "new-only"}))
      ->group(queries);
  app.add_option("--not-stored", o->not_stored_file,
                 "write the frames not stored or answered here (CSV) instead of listing them")
      ->type_name("FILE")
      ->check(OutputFile())
      ->group(delivery);

  AddMetricsFlags(app, &o->metrics);

  // `given` lives as long as this callback: the input options write into it.
  app.final_callback([&app, o, given] {
    std::vector<std::pair<std::string, std::string>> flags;
    for (const GivenValue& v : ValuesInOrder(app, kInputFlagNames)) flags.emplace_back(v.name, v.value);
    o->inputs = InputsInOrder(flags);
    for (const InputOptions& in : o->inputs) CheckInputExists(in);
    o->Check();
  });
}

}  // namespace vpr::extractor
