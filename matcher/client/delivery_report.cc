#include "delivery_report.h"

#include <algorithm>

#include "io/answers_csv.h"
#include "io/atomic_file.h"
#include "util/check.h"

namespace vpr::client {

std::string ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kStored: return "stored";
    case Outcome::kDuplicate: return "duplicate";
    case Outcome::kAnswered: return "answered";
    case Outcome::kRejected: return "rejected";
    case Outcome::kUnconfirmed: return "unconfirmed";
    case Outcome::kFailed: return "failed";
  }
  return "?";
}

bool Delivered(Outcome outcome) {
  return outcome == Outcome::kStored || outcome == Outcome::kDuplicate || outcome == Outcome::kAnswered;
}

DeliveryReport::DeliveryReport(std::vector<std::string> sources) : sources_(std::move(sources)) {}

void DeliveryReport::Add(FrameOutcome outcome) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_[{outcome.frame.source, outcome.outcome}];
  outcomes_.push_back(std::move(outcome));
}

size_t DeliveryReport::Count(const std::string& source, Outcome outcome) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = counts_.find({source, outcome});
  return it == counts_.end() ? 0 : it->second;
}

bool DeliveryReport::AllDelivered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::all_of(outcomes_.begin(), outcomes_.end(), [](const FrameOutcome& o) { return Delivered(o.outcome); });
}

size_t DeliveryReport::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcomes_.size();
}

size_t DeliveryReport::Count(Outcome outcome) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::count_if(outcomes_.begin(), outcomes_.end(), [&](const FrameOutcome& o) { return o.outcome == outcome; });
}

size_t DeliveryReport::Rank(const std::string& source) const {
  return std::find(sources_.begin(), sources_.end(), source) - sources_.begin();
}

std::vector<FrameOutcome> DeliveryReport::NotDelivered() const {
  std::vector<FrameOutcome> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const FrameOutcome& o : outcomes_)
      if (!Delivered(o.outcome)) out.push_back(o);
  }
  std::sort(out.begin(), out.end(), [&](const FrameOutcome& a, const FrameOutcome& b) {
    const size_t ra = Rank(a.frame.source), rb = Rank(b.frame.source);
    return ra != rb ? ra < rb : a.frame.frame < b.frame.frame;
  });
  return out;
}

std::string DeliveryReport::Summary(const std::string& not_stored_file) const {
  std::vector<FrameOutcome> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    all = outcomes_;
  }
  std::string text;
  // Per input, in command-line order; an input with no frame at all still gets its line.
  for (const std::string& source : sources_) {
    std::map<Outcome, size_t> n;
    size_t enrolled = 0;
    Role role = Role::kReference;
    for (const FrameOutcome& o : all) {
      if (o.frame.source != source) continue;
      ++n[o.outcome];
      enrolled += o.enrolled;
      role = o.frame.role;
    }
    if (role == Role::kQuery) {
      text += detail::Concat("  ", source, " queries: answered ", n[Outcome::kAnswered], ", rejected ",
                             n[Outcome::kRejected], ", unconfirmed ", n[Outcome::kUnconfirmed], ", failed ",
                             n[Outcome::kFailed], "\n");
    } else if (role == Role::kMap) {
      text += detail::Concat("  ", source, " map requests: answered ", n[Outcome::kAnswered], " (enrolled ", enrolled,
                             ", known places not enrolled ", n[Outcome::kAnswered] - enrolled, "), rejected ",
                             n[Outcome::kRejected], ", unconfirmed ", n[Outcome::kUnconfirmed], ", failed ",
                             n[Outcome::kFailed], "\n");
    } else {
      text += detail::Concat("  ", source, " enrolments: stored ", n[Outcome::kStored] + n[Outcome::kDuplicate],
                             " (duplicates already stored ", n[Outcome::kDuplicate], "), rejected ",
                             n[Outcome::kRejected], ", unconfirmed ", n[Outcome::kUnconfirmed], ", failed ",
                             n[Outcome::kFailed], "\n");
    }
  }
  // Reasons grouped: one line per distinct (outcome, reason), most frequent first.
  std::map<std::pair<Outcome, std::string>, size_t> reasons;
  for (const FrameOutcome& o : all)
    if (!Delivered(o.outcome)) ++reasons[{o.outcome, o.reason}];
  std::vector<std::pair<std::pair<Outcome, std::string>, size_t>> grouped(reasons.begin(), reasons.end());
  std::stable_sort(grouped.begin(), grouped.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [what, count] : grouped)
    text += detail::Concat("  ", ToString(what.first), " ", count, ": ", what.second, "\n");
  const std::vector<FrameOutcome> missing = NotDelivered();
  if (missing.empty()) {
    text += detail::Concat("  every one of the ", all.size(), " frames was stored or answered\n");
  } else if (!not_stored_file.empty()) {
    text += detail::Concat("  not stored or answered: ", missing.size(), " of ", all.size(), " frames, listed in ",
                           not_stored_file, "\n");
  } else {
    text += detail::Concat("  not stored or answered: ", missing.size(), " of ", all.size(), " frames:\n");
    for (const FrameOutcome& o : missing)
      text += detail::Concat("    ", o.frame.source, " frame ", o.frame.frame,
                             o.frame.frame_id.empty() ? "" : " (" + o.frame.frame_id + ")", ": ", ToString(o.outcome),
                             "\n");
  }
  return text;
}

void DeliveryReport::WriteNotDelivered(const std::string& path) const {
  std::string csv = "source,frame,frame_id,role,outcome,attempts,reason\n";
  for (const FrameOutcome& o : NotDelivered())
    csv += detail::Concat(CsvField(o.frame.source), ",", o.frame.frame, ",", CsvField(o.frame.frame_id), ",",
                          ToString(o.frame.role), ",", ToString(o.outcome), ",", o.attempts, ",", CsvField(o.reason),
                          "\n");
  try {
    WriteFileAtomically(path, std::vector<uint8_t>(csv.begin(), csv.end()));
  } catch (const Error& e) {
    Fail("--not-stored ", path, ": ", e.what());
  }
}

}  // namespace vpr::client
