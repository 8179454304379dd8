// What became of every frame a confirmed sender (vpr-extractor, `vpr enrol`) was given: stored
// (the matcher's ANSWER_ENROLLED, written after its journal), a duplicate of a reference stored
// before this run, rejected (ANSWER_ERROR, with the matcher's reason), unconfirmed (no answer by
// the deadline), or failed before it could be sent (unreadable image, encoding error); queries and
// map requests: answered (a map request: enrolled or not), rejected, unconfirmed, failed. The
// summary counts them per input, groups the reasons, and lists (or writes, --not-stored FILE) every
// frame that was not stored or answered, so that a retry can send just those.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "delivery_request.h"

namespace vpr::client {

enum class Outcome {
  kStored,       // ENROLLED: a new reference, or on a re-send this run's own earlier try
  kDuplicate,    // ENROLLED with `duplicate` to the first try: stored before this run under the key
  kAnswered,     // a query's answer (MATCHES), a map request's (MAPPED)
  kRejected,     // ANSWER_ERROR: the matcher refused it (reason)
  kUnconfirmed,  // sent (or waiting to be sent) but no answer by the deadline
  kFailed,       // never sent: unreadable, not encodable, or refused by the wire's bounds
};
std::string ToString(Outcome outcome);
// Stored, duplicate (already stored) or answered: what exit 0 needs of every frame.
bool Delivered(Outcome outcome);

struct FrameOutcome {
  FrameInfo frame;
  Outcome outcome = Outcome::kUnconfirmed;
  std::string reason;  // rejected, unconfirmed, failed: why
  int attempts = 0;    // times sent
  bool enrolled = false;  // a map request answered: the matcher also enrolled it (not a known place)
  double seconds_to_answer = 0;  // from the first send to the matcher's answer that resolved it; 0: no answer
};

// Thread-safe: workers add failures, the delivery window adds answers, the service reads at the end.
class DeliveryReport {
 public:
  // `sources`: the inputs' source ids, in command-line order (the order of the summary and lists).
  explicit DeliveryReport(std::vector<std::string> sources);

  void Add(FrameOutcome outcome);
  // Every frame added was delivered (none rejected, unconfirmed or failed).
  bool AllDelivered() const;
  size_t size() const;
  size_t Count(Outcome outcome) const;
  size_t Count(const std::string& source, Outcome outcome) const;  // of one input
  // The frames not delivered, by input order then frame.
  std::vector<FrameOutcome> NotDelivered() const;

  // The lines the extractor's summary ends with: per input its outcome counts, the rejection and
  // failure reasons grouped and counted, and the frames not delivered (listed, or "written to
  // <not_stored_file>" when that is not empty).
  std::string Summary(const std::string& not_stored_file) const;
  // The frames not delivered as CSV (source,frame,frame_id,role,outcome,attempts,reason; header
  // first; written atomically). Throws vpr::Error naming the file.
  void WriteNotDelivered(const std::string& path) const;

 private:
  size_t Rank(const std::string& source) const;

  const std::vector<std::string> sources_;
  mutable std::mutex mutex_;
  std::vector<FrameOutcome> outcomes_;
  std::map<std::pair<std::string, Outcome>, size_t> counts_;  // by source and outcome, for the status
};

}  // namespace vpr::client
