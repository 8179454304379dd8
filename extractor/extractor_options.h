// Everything vpr-extractor is told on its command line (extractor_flags.h binds it), with the
// defaults in one place.
#pragma once

#include <string>
#include <vector>

#include "dds/participant.h"
#include "delivery_request.h"
#include "io/image_decode.h"
#include "metrics/metrics_endpoint.h"
#include "vlad/vlad_encoder.h"

namespace vpr::extractor {

enum class InputKind {
  kImageFolder,   // --images DIR: every image file, in file-name order
  kVideoFile,     // --video FILE: every frame, through cv::VideoCapture
  kCameraDevice,  // --camera-device N: a local camera through cv::VideoCapture (live)
  kDdsCamera,     // --dds-camera NAME: ROS 2 images on rt/NAME/image_raw, or .../image_raw/compressed (live)
  kDdsTopic,      // --dds-topic TOPIC: ROS 2 images on rt/TOPIC, any name (live)
};

// What a DDS input reads (--transport): one type on one topic, so that a camera publishing through
// image_transport (both at once) is encoded once.
enum class Transport {
  kRaw,         // sensor_msgs/Image (image_raw)
  kCompressed,  // sensor_msgs/CompressedImage (image_raw/compressed)
};

// reference (enrol), query, map (query, then enrol): matcher/client/delivery_request.h.
using Role = client::Role;

struct InputOptions {
  InputKind kind = InputKind::kImageFolder;
  std::string location;  // folder, video file, device number, or camera name
  std::string source;    // source id on the wire; empty = DefaultSourceId()
  Role role = Role::kReference;
  bool role_given = false;  // --role was given for it: a live input must choose (Check)
  Transport transport = Transport::kRaw;  // --transport: DDS inputs only
  // --max-rate: keyframing, DDS inputs only: at most this many frames a second by capture time (the
  // header stamp), the others skipped before decoding (counted as skipped); 0 = every frame.
  double max_rate_hz = 0;

  // Live inputs cannot wait for the pipeline, so their frames may be dropped (and are counted).
  bool live() const {
    return kind == InputKind::kCameraDevice || kind == InputKind::kDdsCamera || kind == InputKind::kDdsTopic;
  }
  bool dds() const { return kind == InputKind::kDdsCamera || kind == InputKind::kDdsTopic; }
  // DDS inputs: the DDS topic read (rt/NAME/image_raw[/compressed], rt/TOPIC); throws vpr::Error
  // naming the flag when the name breaks ROS 2's rules.
  std::string DdsTopic() const;
  // Folder name, video file stem, "camera<N>", the DDS camera name or the ROS 2 topic, without a
  // leading slash ("/zed/left/image_rect_color" -> "zed/left/image_rect_color").
  std::string DefaultSourceId() const;
  std::string SourceId() const { return source.empty() ? DefaultSourceId() : source; }
  // "day_left (folder, reference)", for logs and the summary.
  std::string Label() const;
};

std::string ToString(InputKind kind);
std::string FlagName(InputKind kind);  // "images", "video", "camera-device", "dds-camera", "dds-topic"
Role ParseRole(const std::string& name);  // "reference" | "query" | "map"; throws otherwise
std::string ToString(Transport transport);            // "raw" | "compressed"
Transport ParseTransport(const std::string& name);    // "raw" | "compressed"; throws otherwise
double ParseMaxRate(const std::string& value);        // a number >= 0 (Hz); throws naming --max-rate

struct ExtractorOptions {
  std::string vocab;          // vocabulary file (required); the model, blob, N and q come from it
  std::string model;          // model spec name or path; empty = the model the vocabulary records
  VladOptions vlad;           // --norm global|intra, --power
  std::vector<InputOptions> inputs;
  dds::DdsOptions dds;        // --domain, --dds-profiles, --dds-profile, --security
  int workers = 0;            // pipeline workers, one network each; 0 = number of cores
  int queue = 16;             // frames waiting between the inputs and the workers, at most
  uint64_t max_pixels = kDefaultMaxPixels;  // --max-pixels: larger frames are refused undecoded (failed)
  int top_k = 0;              // queries: matches asked for; 0 = the matcher's default
  std::vector<std::string> include_sources;  // queries: match only these reference sources (empty = all)
  std::vector<std::string> exclude_sources;  // queries: never match these sources
  int exclude_recent_frames = 0;      // queries and map: not the query's own source's last M frames (loop closure)
  double exclude_recent_seconds = 0;  // queries: nor its references younger than this
  std::string answers_csv;    // wait for the answers to this run's queries and write them here
  int wait_matcher_ms = 10000;  // before folder/video input: wait this long for a subscriber; fail if none
  int finish_timeout_ms = 30000;  // at the end: wait this long for the matcher's answers (a paused or
                                  // restarted matcher included)
  int stats_interval_ms = 10000;  // period of the counters log line; 0 = only the final summary
  int status_period_ms = 1000;    // --status-period-ms: ExtractorStatus publication period; 0 = none
  bool exit_when_done = false;    // exit once every folder/video frame is answered (stored or not)
  // Delivery (docs/dds.md, "Extractor: acknowledgement and retries"):
  int max_in_flight = 128;        // requests held until the matcher answers them; the pipeline waits beyond
  int resend_after_ms = 2000;     // unanswered this long (and a probe answered): sent again
  bool allow_duplicates = false;  // store frames even when an earlier run stored the same source and frame
  std::string not_stored_file;    // write the frames not stored (or not answered) here as CSV
  bool enrol_new_only = false;    // --enrol new-only: a map input's frame is enrolled only at a new place
  MetricsOptions metrics;         // --metrics-port, --metrics-bind: the Prometheus endpoint (off by default)

  // Throws vpr::Error naming the flag that is wrong.
  void Check() const;
  bool HasQueries() const;     // an input with --role query
  bool HasRole(Role role) const;
  bool HasLiveInputs() const;
};

// The inputs from their flags in the order given, (name without "--", value) pairs: each images /
// video / camera-device / dds-camera / dds-topic starts an input; source, role, transport and
// max-rate apply to the input just before them (given before any input, or twice for one input, they
// are an error; transport and max-rate only after a DDS input).
std::vector<InputOptions> InputsInOrder(const std::vector<std::pair<std::string, std::string>>& flags);

}  // namespace vpr::extractor
