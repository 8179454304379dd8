// What the matcher does with one request, independent of DDS: a Descriptor (enrol or query) or a
// Command in, the Answer to send back out. The service (matcher_service.h) only moves samples between
// DDS and this class.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "Answer.h"
#include "Command.h"
#include "Descriptor.h"
#include "database_writer.h"
#include "db/reference_database.h"
#include "request_validation.h"
#include "shard_identity.h"
#include "util/log.h"

namespace vpr::matcher {

using Clock = std::chrono::steady_clock;

struct HandlerOptions {
  std::string matcher_id = "matcher";  // echoed in every answer
  int default_top_k = 10;              // matches per query when the request's top_k is 0
  float new_place_threshold = 0.1f;    // known_place = best score >= this
  ShardIdentity shard;                 // which enrolments are this matcher's; echoed in every answer
  // Where refusals (rate-limited per client and reason), changes and failures are logged, one line
  // each; nullptr = the process's log (ProcessLog()).
  Logger* log = nullptr;
  // Called with each refusal's kind ("vocabulary", "shape", "command", ...: RequestStatus::kind) for
  // the metrics; empty = nothing. Runs on the handling thread: must not block.
  std::function<void(const std::string& kind)> on_rejected;
};

// A request as taken off DDS, with when.
struct ReceivedDescriptor {
  vpr::msg::Descriptor request;
  Clock::time_point received;
};

// Counts since start-up, as published in MatcherStatus.
struct RequestCounters {
  uint64_t queries = 0;     // queries answered with matches
  uint64_t enrolments = 0;  // references added
  uint64_t rejected = 0;    // descriptors and commands refused (answered ANSWER_ERROR)
  uint64_t not_mine = 0;    // enrolments ignored because another shard owns them
};

// Thread-safety: HandleDescriptor and HandleCommand may run on several threads at once; enrolments
// are serialised by the DatabaseWriter, queries search concurrently.
class RequestHandler {
 public:
  RequestHandler(VocabularyIdentity vocabulary, const ReferenceDatabase& database, DatabaseWriter& writer,
                 HandlerOptions options);

  // Whether this matcher handles `request`: every query (each shard searches its own references), and
  // any other descriptor (enrolments, also malformed ones) only when this shard owns its (source,
  // frame). The others are to be dropped without an answer (the owner answers); counted as not_mine.
  bool IsMine(const vpr::msg::Descriptor& request);

  // Enrols (ROLE_REFERENCE) or searches (ROLE_QUERY). A refused request gives an ANSWER_ERROR with
  // the reason, a log line naming source, frame and client, and one more `rejected`; the database is
  // unchanged. Only std::bad_alloc escapes. `request`'s words and values are moved out.
  vpr::msg::Answer HandleDescriptor(vpr::msg::Descriptor& request, Clock::time_point received);

  // Enrolments that arrived one after the other, handled as HandleDescriptor would one by one, but
  // the accepted ones applied together (one journal write and sync in durable mode), in this order;
  // the answers are in the same order. Words and values are moved out of the requests.
  std::vector<vpr::msg::Answer> HandleEnrolments(std::vector<ReceivedDescriptor>& requests);

  // "save" (snapshot now), "ping", "remove" (a reference by its global id: the shard that holds it
  // removes it, the others answer 0 removed) and "remove_source" (all references of a source, on
  // every shard); anything else is refused like a malformed descriptor. A removal is journalled
  // before it is answered, like an enrolment.
  vpr::msg::Answer HandleCommand(const vpr::msg::Command& request, Clock::time_point received);

  RequestCounters counters() const;
  const VocabularyIdentity& vocabulary() const { return vocabulary_; }
  const HandlerOptions& options() const { return options_; }

 private:
  vpr::msg::Answer Refuse(vpr::msg::Answer answer, const std::string& who, const std::string& reason,
                          const std::string& kind);
  void Enrol(vpr::msg::Descriptor& request, vpr::msg::Answer& answer);
  void Query(vpr::msg::Descriptor& request, vpr::msg::Answer& answer);
  vpr::msg::Answer Remove(const vpr::msg::Command& request, vpr::msg::Answer answer, const std::string& who);
  vpr::msg::Answer Begin(const std::string& client_id, uint64_t sequence_number) const;

  const VocabularyIdentity vocabulary_;
  const ReferenceDatabase& database_;
  DatabaseWriter& writer_;
  HandlerOptions options_;
  std::atomic<uint64_t> queries_{0};
  std::atomic<uint64_t> enrolments_{0};
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> not_mine_{0};
};

// Milliseconds from `start` to now.
float MillisecondsSince(Clock::time_point start);

}  // namespace vpr::matcher
