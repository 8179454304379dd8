#include "extractor/extractor_options.h"

#include <filesystem>
#include <map>
#include <set>

#include "dds/topics.h"
#include "util/check.h"

namespace vpr::extractor {

std::string ToString(InputKind kind) {
  switch (kind) {
    case InputKind::kImageFolder: return "folder";
    case InputKind::kVideoFile: return "video";
    case InputKind::kCameraDevice: return "camera device";
    case InputKind::kDdsCamera: return "dds camera";
    case InputKind::kDdsTopic: return "dds topic";
  }
  return "?";
}

std::string FlagName(InputKind kind) {
  switch (kind) {
    case InputKind::kImageFolder: return "images";
    case InputKind::kVideoFile: return "video";
    case InputKind::kCameraDevice: return "camera-device";
    case InputKind::kDdsCamera: return "dds-camera";
    case InputKind::kDdsTopic: return "dds-topic";
  }
  return "?";
}

Role ParseRole(const std::string& name) {
  if (name == "reference") return Role::kReference;
  if (name == "query") return Role::kQuery;
  if (name == "map") return Role::kMap;
  Fail("--role must be 'reference', 'query' or 'map', got '", name, "'");
}

std::string ToString(Transport transport) { return transport == Transport::kCompressed ? "compressed" : "raw"; }

Transport ParseTransport(const std::string& name) {
  if (name == "raw") return Transport::kRaw;
  if (name == "compressed") return Transport::kCompressed;
  Fail("--transport must be 'raw' (sensor_msgs/Image) or 'compressed' (sensor_msgs/CompressedImage), got '", name,
       "'");
}

double ParseMaxRate(const std::string& value) {
  double hz = -1;
  size_t used = 0;
  try {
    hz = std::stod(value, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  VPR_CHECK(used > 0 && used == value.size() && hz >= 0 && hz <= 1e6,
            "--max-rate takes frames per second, a number in [0, 1e6] (0 = every frame), got '", value, "'");
  return hz;
}

std::string InputOptions::DdsTopic() const {
  try {
    if (kind == InputKind::kDdsTopic) return dds::RosTopic(location);
    return transport == Transport::kCompressed ? dds::CompressedImageTopic(location) : dds::ImageTopic(location);
  } catch (const Error& e) {
    Fail("--", FlagName(kind), ": ", e.what());
  }
}

std::string InputOptions::DefaultSourceId() const {
  switch (kind) {
    case InputKind::kImageFolder: {
      std::filesystem::path p(location);
      if (p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
      return p.filename().string();
    }
    case InputKind::kVideoFile: return std::filesystem::path(location).stem().string();
    case InputKind::kCameraDevice: return "camera" + location;
    case InputKind::kDdsCamera:
    case InputKind::kDdsTopic: return location.substr(!location.empty() && location[0] == '/' ? 1 : 0);
  }
  return location;
}

std::string InputOptions::Label() const { return SourceId() + " (" + ToString(kind) + ", " + ToString(role) + ")"; }

bool ExtractorOptions::HasQueries() const { return HasRole(Role::kQuery); }

bool ExtractorOptions::HasRole(Role role) const {
  for (const auto& in : inputs)
    if (in.role == role) return true;
  return false;
}

bool ExtractorOptions::HasLiveInputs() const {
  for (const auto& in : inputs)
    if (in.live()) return true;
  return false;
}

void ExtractorOptions::Check() const {
  VPR_CHECK(!vocab.empty(), "--vocab FILE is required (train one with `vpr vocab train`)");
  VPR_CHECK(!inputs.empty(),
            "no input: give --images DIR, --video FILE, --camera-device N, --dds-camera NAME or --dds-topic TOPIC");
  vlad.Check();
  dds.Check();
  VPR_CHECK(workers >= 0, "--workers must be >= 0 (0 = number of cores), got ", workers);
  VPR_CHECK(queue >= 1, "--queue must be >= 1, got ", queue);
  VPR_CHECK(max_pixels >= 1, "--max-pixels must be at least 1, got ", max_pixels);
  VPR_CHECK(top_k >= 0, "--top-k must be >= 0 (0 = matcher default), got ", top_k);
  VPR_CHECK(exclude_recent_frames >= 0, "--exclude-recent-frames must be >= 0 (0 = off), got ", exclude_recent_frames);
  VPR_CHECK(exclude_recent_seconds >= 0 && exclude_recent_seconds < 9e9,
            "--exclude-recent-seconds must be in [0, 9e9) (0 = off), got ", exclude_recent_seconds);
  VPR_CHECK(wait_matcher_ms >= 0, "--wait-matcher-ms must be >= 0, got ", wait_matcher_ms);
  VPR_CHECK(finish_timeout_ms >= 0, "--finish-timeout-ms must be >= 0, got ", finish_timeout_ms);
  VPR_CHECK(max_in_flight >= 1, "--max-in-flight must be >= 1, got ", max_in_flight);
  VPR_CHECK(resend_after_ms >= 1, "--resend-after-ms must be >= 1, got ", resend_after_ms);
  VPR_CHECK(stats_interval_ms >= 0, "--stats-interval-ms must be >= 0, got ", stats_interval_ms);
  VPR_CHECK(status_period_ms >= 0 && status_period_ms <= 3600 * 1000,
            "--status-period-ms must be in [0, 3600000] (0 = no status), got ", status_period_ms);
  metrics.Check();
  std::map<std::string, std::string> seen;
  for (const auto& in : inputs) {
    VPR_CHECK(!in.location.empty(), "--", FlagName(in.kind), " input with an empty argument");
    if (in.dds()) in.DdsTopic();  // throws naming the flag and the rule
    VPR_CHECK(in.max_rate_hz == 0 || in.dds(), "--max-rate applies to --dds-camera and --dds-topic inputs, not --",
              FlagName(in.kind), " ", in.location);
    VPR_CHECK(in.max_rate_hz >= 0, "--max-rate must be >= 0 (0 = every frame), got ", in.max_rate_hz);
    const std::string id = in.SourceId();
    VPR_CHECK(!id.empty(), "input '", in.location, "' has an empty source id; give --source ID after it");
    VPR_CHECK(!seen.count(id), "inputs '", seen[id], "' and '", in.location, "' both have source id '", id,
              "'; give one of them --source ID");
    seen[id] = in.location;
    // A live camera enrolling every frame by default filled maps silently: its role is a choice.
    VPR_CHECK(!in.live() || in.role_given, "--", FlagName(in.kind), " ", in.location,
              " is a live camera: choose its role with --role after it: reference (enrol every frame), query "
              "(localise only) or map (localise, and enrol the frames: --enrol all|new-only)");
    if (in.kind == InputKind::kCameraDevice) {
      VPR_CHECK(in.location.find_first_not_of("0123456789") == std::string::npos,
                "--camera-device takes a device number (0 for /dev/video0), got '", in.location, "'");
    }
  }
  VPR_CHECK(!exit_when_done || !HasLiveInputs(),
            "--exit-when-done needs every input to be --images or --video (a live camera never ends)");
  VPR_CHECK(answers_csv.empty() || HasQueries() || HasRole(Role::kMap),
            "--answers-csv needs at least one input with --role query or --role map");
  VPR_CHECK(!enrol_new_only || HasRole(Role::kMap), "--enrol new-only needs at least one input with --role map");
}

std::vector<InputOptions> InputsInOrder(const std::vector<std::pair<std::string, std::string>>& flags) {
  static const std::map<std::string, InputKind> kInputFlags = {{"images", InputKind::kImageFolder},
                                                               {"video", InputKind::kVideoFile},
                                                               {"camera-device", InputKind::kCameraDevice},
                                                               {"dds-camera", InputKind::kDdsCamera},
                                                               {"dds-topic", InputKind::kDdsTopic}};
  std::vector<InputOptions> inputs;
  std::map<size_t, std::set<std::string>> given;  // input index -> modifiers already given
  for (const auto& [name, value] : flags) {
    const auto kind = kInputFlags.find(name);
    if (kind != kInputFlags.end()) {
      InputOptions in;
      in.kind = kind->second;
      in.location = value;
      inputs.push_back(in);
    } else if (name == "source" || name == "role" || name == "transport" || name == "max-rate") {
      VPR_CHECK(!inputs.empty(), "--", name, " ", value,
                " comes before any input; put it after the --images/--video/--camera-device/--dds-camera/--dds-topic "
                "it tags");
      VPR_CHECK(given[inputs.size() - 1].insert(name).second, "--", name, " given twice for input '",
                inputs.back().location, "'");
      const bool dds_only = name == "transport" || name == "max-rate";
      VPR_CHECK(!dds_only || inputs.back().dds(), "--", name, " ", value,
                " applies to --dds-camera and --dds-topic inputs, not to --", FlagName(inputs.back().kind), " ",
                inputs.back().location);
      if (name == "source") {
        inputs.back().source = value;
      } else if (name == "role") {
        inputs.back().role = ParseRole(value);
        inputs.back().role_given = true;
      } else if (name == "transport") {
        inputs.back().transport = ParseTransport(value);
      } else {
        inputs.back().max_rate_hz = ParseMaxRate(value);
      }
    } else {
      Fail("'--", name, "' is not an input flag");
    }
  }
  return inputs;
}

}  // namespace vpr::extractor
