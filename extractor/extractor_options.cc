#include "extractor/extractor_options.h"

#include <filesystem>
#include <map>
#include <set>

#include "util/check.h"

namespace vpr::extractor {

std::string ToString(InputKind kind) {
  switch (kind) {
    case InputKind::kImageFolder: return "folder";
    case InputKind::kVideoFile: return "video";
    case InputKind::kCameraDevice: return "camera device";
    case InputKind::kDdsCamera: return "dds camera";
  }
  return "?";
}

std::string FlagName(InputKind kind) {
  switch (kind) {
    case InputKind::kImageFolder: return "images";
    case InputKind::kVideoFile: return "video";
    case InputKind::kCameraDevice: return "camera-device";
    case InputKind::kDdsCamera: return "dds-camera";
  }
  return "?";
}

std::string ToString(Role role) { return role == Role::kQuery ? "query" : "reference"; }

Role ParseRole(const std::string& name) {
  if (name == "reference") return Role::kReference;
  if (name == "query") return Role::kQuery;
  Fail("--role must be 'reference' or 'query', got '", name, "'");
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
    case InputKind::kDdsCamera: return location;
  }
  return location;
}

std::string InputOptions::Label() const { return SourceId() + " (" + ToString(kind) + ", " + ToString(role) + ")"; }

bool ExtractorOptions::HasQueries() const {
  for (const auto& in : inputs)
    if (in.role == Role::kQuery) return true;
  return false;
}

bool ExtractorOptions::HasLiveInputs() const {
  for (const auto& in : inputs)
    if (in.live()) return true;
  return false;
}

void ExtractorOptions::Check() const {
  VPR_CHECK(!vocab.empty(), "--vocab FILE is required (train one with `vpr vocab train`)");
  VPR_CHECK(!inputs.empty(), "no input: give --images DIR, --video FILE, --camera-device N or --dds-camera NAME");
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
  metrics.Check();
  std::map<std::string, std::string> seen;
  for (const auto& in : inputs) {
    VPR_CHECK(!in.location.empty(), "--", FlagName(in.kind), " input with an empty argument");
    const std::string id = in.SourceId();
    VPR_CHECK(!id.empty(), "input '", in.location, "' has an empty source id; give --source ID after it");
    VPR_CHECK(!seen.count(id), "inputs '", seen[id], "' and '", in.location, "' both have source id '", id,
              "'; give one of them --source ID");
    seen[id] = in.location;
    if (in.kind == InputKind::kCameraDevice) {
      VPR_CHECK(in.location.find_first_not_of("0123456789") == std::string::npos,
                "--camera-device takes a device number (0 for /dev/video0), got '", in.location, "'");
    }
  }
  VPR_CHECK(!exit_when_done || !HasLiveInputs(),
            "--exit-when-done needs every input to be --images or --video (a live camera never ends)");
  VPR_CHECK(answers_csv.empty() || HasQueries(), "--answers-csv needs at least one input with --role query");
}

std::vector<InputOptions> InputsInOrder(const std::vector<std::pair<std::string, std::string>>& flags) {
  static const std::map<std::string, InputKind> kInputFlags = {{"images", InputKind::kImageFolder},
                                                               {"video", InputKind::kVideoFile},
                                                               {"camera-device", InputKind::kCameraDevice},
                                                               {"dds-camera", InputKind::kDdsCamera}};
  std::vector<InputOptions> inputs;
  std::map<size_t, std::set<std::string>> given;  // input index -> modifiers already given
  for (const auto& [name, value] : flags) {
    const auto kind = kInputFlags.find(name);
    if (kind != kInputFlags.end()) {
      InputOptions in;
      in.kind = kind->second;
      in.location = value;
      inputs.push_back(in);
    } else if (name == "source" || name == "role") {
      VPR_CHECK(!inputs.empty(), "--", name, " ", value,
                " comes before any input; put it after the --images/--video/--camera-device/--dds-camera it tags");
      VPR_CHECK(given[inputs.size() - 1].insert(name).second, "--", name, " given twice for input '",
                inputs.back().location, "'");
      if (name == "source") {
        inputs.back().source = value;
      } else {
        inputs.back().role = ParseRole(value);
      }
    } else {
      Fail("'--", name, "' is not an input flag");
    }
  }
  return inputs;
}

}  // namespace vpr::extractor
