// Everything vpr-extractor is told on its command line (extractor_flags.h binds it), with the
// defaults in one place.
#pragma once

#include <string>
#include <vector>

#include "dds/participant.h"
#include "io/image_decode.h"
#include "metrics/metrics_endpoint.h"
#include "vlad/vlad_encoder.h"

namespace vpr::extractor {

enum class InputKind {
  kImageFolder,   // --images DIR: every image file, in file-name order
  kVideoFile,     // --video FILE: every frame, through cv::VideoCapture
  kCameraDevice,  // --camera-device N: a local camera through cv::VideoCapture (live)
  kDdsCamera,     // --dds-camera NAME: ROS 2 images on rt/NAME/image_raw[/compressed] (live)
};

enum class Role { kReference, kQuery };

struct InputOptions {
  InputKind kind = InputKind::kImageFolder;
  std::string location;  // folder, video file, device number, or camera name
  std::string source;    // source id on the wire; empty = DefaultSourceId()
  Role role = Role::kReference;

  // Live inputs cannot wait for the pipeline, so their frames may be dropped (and are counted).
  bool live() const { return kind == InputKind::kCameraDevice || kind == InputKind::kDdsCamera; }
  // Folder name, video file stem, "camera<N>", or the DDS camera name.
  std::string DefaultSourceId() const;
  std::string SourceId() const { return source.empty() ? DefaultSourceId() : source; }
  // "day_left (folder, reference)", for logs and the summary.
  std::string Label() const;
};

std::string ToString(InputKind kind);
std::string FlagName(InputKind kind);  // "images", "video", "camera-device", "dds-camera"
std::string ToString(Role role);
Role ParseRole(const std::string& name);  // "reference" | "query"; throws otherwise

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
  int exclude_recent_frames = 0;      // queries: not the query's own source's last M frames (loop closure)
  double exclude_recent_seconds = 0;  // queries: nor its references younger than this
  std::string answers_csv;    // wait for the answers to this run's queries and write them here
  int wait_matcher_ms = 10000;  // before folder/video input: wait this long for a subscriber; fail if none
  int finish_timeout_ms = 30000;  // at the end: wait this long for the matcher's answers (a paused or
                                  // restarted matcher included)
  int stats_interval_ms = 10000;  // period of the counters log line; 0 = only the final summary
  bool exit_when_done = false;    // exit once every folder/video frame is answered (stored or not)
  // Delivery (docs/dds.md, "Extractor: acknowledgement and retries"):
  int max_in_flight = 128;        // requests held until the matcher answers them; the pipeline waits beyond
  int resend_after_ms = 2000;     // unanswered this long (and a probe answered): sent again
  bool allow_duplicates = false;  // store frames even when an earlier run stored the same source and frame
  std::string not_stored_file;    // write the frames not stored (or not answered) here as CSV
  MetricsOptions metrics;         // --metrics-port, --metrics-bind: the Prometheus endpoint (off by default)

  // Throws vpr::Error naming the flag that is wrong.
  void Check() const;
  bool HasQueries() const;
  bool HasLiveInputs() const;
};

// The inputs from their flags in the order given, (name without "--", value) pairs: each images /
// video / camera-device / dds-camera starts an input; source and role apply to the input just
// before them (given before any input, or twice for one input, they are an error).
std::vector<InputOptions> InputsInOrder(const std::vector<std::pair<std::string, std::string>>& flags);

}  // namespace vpr::extractor
