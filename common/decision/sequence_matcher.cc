#include "decision/sequence_matcher.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "decision/margin.h"
#include "util/check.h"

namespace vpr {

void SequenceOptions::Check() const {
  VPR_CHECK(length >= 1, "sequence: length must be >= 1 queries, got ", length);
  VPR_CHECK(std::isfinite(min_speed) && std::isfinite(max_speed) && min_speed > 0.f && min_speed <= max_speed,
            "sequence: speeds must satisfy 0 < min <= max, got ", min_speed, "..", max_speed);
  VPR_CHECK(std::isfinite(speed_step) && speed_step > 0.f, "sequence: speed step must be > 0, got ", speed_step);
  VPR_CHECK((max_speed - min_speed) / speed_step <= 1000.f, "sequence: ", min_speed, "..", max_speed, " in steps of ",
            speed_step, " are more than 1000 speeds");
  VPR_CHECK(max_frame_gap >= 1, "sequence: frame gap must be >= 1, got ", max_frame_gap);
  VPR_CHECK(max_time_gap_ns >= 0, "sequence: time gap must be >= 0 ns (0 = off), got ", max_time_gap_ns);
  VPR_CHECK(margin_window >= 0, "sequence: margin window must be >= 0 frames, got ", margin_window);
  VPR_CHECK(top_k >= 1, "sequence: top_k must be >= 1, got ", top_k);
}

std::vector<double> SequenceOptions::Speeds() const {
  std::vector<double> out;
  // In double from the integer step count, so the last speed is not lost to accumulated rounding.
  for (int i = 0;; ++i) {
    const double v = static_cast<double>(min_speed) + i * static_cast<double>(speed_step);
    if (v > static_cast<double>(max_speed) + 1e-6) break;
    out.push_back(v);
  }
  return out;
}

void ParseSpeedRange(const std::string& text, SequenceOptions* options) {
  std::vector<float> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t colon = text.find(':', start);
    const std::string part = text.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    size_t used = 0;
    float v = NAN;
    try {
      v = std::stof(part, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    VPR_CHECK(used > 0 && used == part.size(), "speeds '", text, "': '", part,
              "' is not a number (expected MIN:MAX or MIN:MAX:STEP)");
    parts.push_back(v);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  VPR_CHECK(parts.size() == 2 || parts.size() == 3, "speeds '", text, "': expected MIN:MAX or MIN:MAX:STEP");
  options->min_speed = parts[0];
  options->max_speed = parts[1];
  if (parts.size() == 3) options->speed_step = parts[2];
}

SequenceMatcher::SequenceMatcher(SequenceOptions options) : options_(options) {
  options_.Check();
  speeds_ = options_.Speeds();
}

namespace {

const SourceScores* Find(const std::vector<SourceScores>& scores, const std::string& source) {
  for (const SourceScores& s : scores)
    if (s.source == source) return &s;
  return nullptr;
}

// Order of end frames: higher score first, then earlier source (index in the current query's list),
// then lower frame.
struct EndFrame {
  float score;
  float speed;
  size_t source;
  int64_t frame;
};
bool EndFrameBefore(const EndFrame& a, const EndFrame& b) {
  if (a.score != b.score) return a.score > b.score;
  if (a.source != b.source) return a.source < b.source;
  return a.frame < b.frame;
}

}  // namespace

SequenceResult SequenceMatcher::Push(int64_t frame, int64_t stamp_ns, std::vector<SourceScores> scores) {
  std::set<std::string> names;
  for (const SourceScores& s : scores)
    VPR_CHECK(names.insert(s.source).second, "sequence: reference source '", s.source, "' listed twice for query frame ",
              frame);
  SequenceResult result;
  bool restart = history_.empty();
  if (!restart) {
    const Query& prev = history_.back();
    restart = frame <= prev.frame || frame - prev.frame > options_.max_frame_gap ||
              (options_.max_time_gap_ns > 0 && stamp_ns - prev.stamp_ns > options_.max_time_gap_ns);
  }
  if (restart) history_.clear();
  result.restarted = restart;
  history_.push_back({frame, stamp_ns, std::move(scores)});
  while (static_cast<int>(history_.size()) > options_.length) history_.pop_front();
  const int l = static_cast<int>(history_.size());
  result.length = l;
  const int needed = (l + 1) / 2;
  const std::vector<SourceScores>& current = history_.back().scores;

  std::vector<EndFrame> ends;
  std::vector<int64_t> offsets(l), previous_offsets;
  std::vector<const SourceScores*> rows(l);
  std::vector<float> sum, best, best_speed;
  std::vector<int> count;
  for (size_t si = 0; si < current.size(); ++si) {
    const SourceScores& cur = current[si];
    const size_t n = cur.scores.size();
    if (n == 0) continue;
    for (int j = 0; j < l; ++j) rows[j] = j == l - 1 ? &cur : Find(history_[j].scores, cur.source);
    best.assign(n, -INFINITY);
    best_speed.assign(n, 0.f);
    previous_offsets.clear();
    for (double v : speeds_) {
      for (int j = 0; j < l; ++j)
        offsets[j] = static_cast<int64_t>(std::floor(v * static_cast<double>(frame - history_[j].frame) + 0.5));
      if (offsets == previous_offsets) continue;  // the same points as the slower speed before
      previous_offsets = offsets;
      sum.assign(n, 0.f);
      count.assign(n, 0);
      for (int j = 0; j < l; ++j) {
        const SourceScores* row = rows[j];
        if (row == nullptr || row->scores.empty()) continue;
        // End frame cur.first_frame + r visits row index r + shift.
        const int64_t shift = cur.first_frame - offsets[j] - row->first_frame;
        const int64_t rn = static_cast<int64_t>(row->scores.size());
        const int64_t lo = std::max<int64_t>(0, -shift), hi = std::min<int64_t>(static_cast<int64_t>(n), rn - shift);
        const float* in = row->scores.data();
        for (int64_t r = lo; r < hi; ++r) {
          const float x = in[r + shift];
          const bool present = x == x;  // not NaN
          sum[r] += present ? x : 0.f;
          count[r] += present;
        }
      }
      // Branch-free (scores are noise to a branch predictor): a line is taken where it is scorable
      // (enough points, the end frame present) and strictly better than the slower speeds' best.
      // Non-short-circuit tests on separate arrays let the compiler vectorise it.
      const float speed = static_cast<float>(v);
      const float* __restrict end_score = cur.scores.data();
      const float* __restrict line_sum = sum.data();
      const int* __restrict line_count = count.data();
      float* __restrict best_score = best.data();
      float* __restrict best_v = best_speed.data();
      for (size_t r = 0; r < n; ++r) {
        const int c = line_count[r];
        const float s = line_sum[r] / static_cast<float>(c > 0 ? c : 1);
        const bool better = (c >= needed) & (end_score[r] == end_score[r]) & (s > best_score[r]);
        best_score[r] = better ? s : best_score[r];
        best_v[r] = better ? speed : best_v[r];
      }
    }
    for (size_t r = 0; r < n; ++r)
      if (best[r] != -INFINITY) ends.push_back({best[r], best_speed[r], si, cur.first_frame + static_cast<int64_t>(r)});
  }
  if (ends.empty()) return result;

  const size_t keep = std::min(ends.size(), static_cast<size_t>(options_.top_k));
  std::partial_sort(ends.begin(), ends.begin() + static_cast<std::ptrdiff_t>(keep), ends.end(), EndFrameBefore);
  auto to_match = [&](const EndFrame& e) { return SequenceMatch{current[e.source].source, e.frame, e.score, e.speed}; };
  for (size_t i = 0; i < keep; ++i) result.top.push_back(to_match(ends[i]));
  result.valid = true;
  result.best = result.top.front();
  // The runner-up over all end frames (not only the top ones).
  bool found = false;
  float runner_up = 0.f;
  for (const EndFrame& e : ends) {
    if (InNeighbourhood(result.best.source, result.best.frame, current[e.source].source, e.frame,
                        options_.margin_window))
      continue;
    if (!found || e.score > runner_up) runner_up = e.score;
    found = true;
  }
  result.margin = result.best.score - (found ? runner_up : 0.f);
  return result;
}

}  // namespace vpr
