// What the matcher does with one request, independent of DDS: a Descriptor (enrol, query, map, ping)
// or a Command in, the Answer to send back out. The service (matcher_service.h) only moves samples
// between DDS and this class.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "Answer.h"
#include "Command.h"
#include "Descriptor.h"
#include "database_writer.h"
#include "db/reference_database.h"
#include "decision/query_decider.h"
#include "log_limiter.h"
#include "request_validation.h"
#include "shard_identity.h"
#include "util/log.h"

namespace vpr::matcher {

using Clock = std::chrono::steady_clock;

struct HandlerOptions {
  std::string matcher_id = "matcher";  // echoed in every answer
  int default_top_k = 10;              // matches per query when the request's top_k is 0
  DeciderOptions decision;             // how queries are decided (re-ranking, margin, sequences, threshold)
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
  vpr_msgs::msg::Descriptor request;
  Clock::time_point received;
  QueryDecider::Ticket ticket;  // a query's place in its source's sequence (RequestHandler::Admit)
};

// Counts since start-up, as published in MatcherStatus.
struct RequestCounters {
  uint64_t queries = 0;          // QUERY and MAP requests answered with matches
  uint64_t enrolments = 0;       // references added
  uint64_t rejected = 0;         // requests refused (answered ANSWER_ERROR)
  uint64_t not_mine = 0;         // enrolments ignored because another shard owns them
  uint64_t duplicates = 0;       // enrolments answered with the id already stored under their key
  uint64_t refused_samples = 0;  // samples that broke a wire bound or did not decode (dds/decode_guard.h)
};

// Thread-safety: HandleQuery and HandleCommand may run on several threads at once; HandleEnrolments
// runs on one thread (the dispatcher), so that an idempotency key looked up is still free when its
// enrolment is added. Queries search concurrently with it.
class RequestHandler {
 public:
  RequestHandler(VocabularyIdentity vocabulary, const ReferenceDatabase& database, DatabaseWriter& writer,
                 HandlerOptions options);

  // Whether this matcher handles `request`: every query, map and ping (each shard searches its own
  // references; a map's enrolment is its owner's), and any other descriptor (enrolments, also
  // malformed ones) only when this shard owns its (source, frame). The others are to be dropped
  // without an answer (the owner answers); counted as not_mine.
  bool IsMine(const vpr_msgs::msg::Descriptor& request);

  // A PING (the client's handshake on this topic): ANSWER_DONE.
  vpr_msgs::msg::Answer HandlePing(const vpr_msgs::msg::Descriptor& request);

  // The query's place in its source's sequence stream: taken for every query in arrival order, on
  // one thread (the dispatcher), before the query goes to a worker; empty for anything but a
  // decodable QUERY, or with sequence matching off.
  QueryDecider::Ticket Admit(const vpr_msgs::msg::Descriptor& request);

  // A QUERY, decided through the QueryDecider (re-ranked matches, margin, the source's sequence, the
  // known-place decision; `ticket` from Admit, or none: then admitted now). Anything else is refused
  // (enrolments go through HandleEnrolments). A refused request gives an ANSWER_ERROR with the
  // reason, a log line naming source, frame and client, and one more `rejected`; an undecodable
  // sample one more `refused_samples` (its log lines rate-limited). Only std::bad_alloc escapes.
  // `request`'s words and values are moved out.
  vpr_msgs::msg::Answer HandleQuery(vpr_msgs::msg::Descriptor& request, Clock::time_point received,
                                    QueryDecider::Ticket ticket = {});

  // ENROL and MAP requests that arrived one after the other, handled in this order, the answers in the
  // same order:
  // - ENROL: a request whose idempotency key (its own, or source + frame) is already stored, or was
  //   enrolled earlier in this batch, is answered ANSWER_ENROLLED with that reference's id and
  //   duplicate = true, nothing journalled (counted as duplicates), unless allow_duplicate. The others
  //   are applied together (one journal write and sync in durable mode).
  // - MAP: searched like a query (seeing every enrolment before it), then enrolled like an ENROL
  //   unless enrol_new_only and the place is known (a repeat of its key: not enrolled again, and the
  //   stored reference of that key left out of the matches, so a retry is answered as the first try
  //   was); ANSWER_MAPPED. On a shard that does not own (source, frame): searched only.
  // Words and values are moved out of the requests.
  std::vector<vpr_msgs::msg::Answer> HandleEnrolments(std::vector<ReceivedDescriptor>& requests);

  // "save" (snapshot now), "ping", "remove" (a reference by its global id: the shard that holds it
  // removes it, the others answer 0 removed) and "remove_source" (all references of a source, on
  // every shard); anything else is refused like a malformed descriptor. A removal is journalled
  // before it is answered, like an enrolment.
  vpr_msgs::msg::Answer HandleCommand(const vpr_msgs::msg::Command& request, Clock::time_point received);

  RequestCounters counters() const;
  const VocabularyIdentity& vocabulary() const { return vocabulary_; }
  const HandlerOptions& options() const { return options_; }

 private:
  struct Batch;
  // `kind`: the refusal's metrics label (RequestStatus::kind).
  vpr_msgs::msg::Answer Refuse(vpr_msgs::msg::Answer answer, const std::string& who, const std::string& reason,
                               const std::string& kind);
  vpr_msgs::msg::Answer RefuseDescriptor(const vpr_msgs::msg::Descriptor& request, const std::string& reason,
                                         const std::string& kind);
  vpr_msgs::msg::Answer Begin(const vpr_msgs::msg::Descriptor& request) const;
  vpr_msgs::msg::Answer Begin(const std::string& client_id, uint64_t sequence_number) const;
  SearchParams ParamsOf(const vpr_msgs::msg::Descriptor& request) const;
  vpr_msgs::msg::Answer Map(vpr_msgs::msg::Descriptor& request);
  // The decider's query of a validated request (its descriptor moved out), searching `params`.
  DeciderQuery DeciderQueryOf(vpr_msgs::msg::Descriptor& request, SearchParams params) const;
  // Logs (rate-limited) that re-ranking was unavailable for references of the list without signatures.
  void NoteWithoutSignature(const DeciderAnswer& decision, const vpr_msgs::msg::Descriptor& request);
  void Apply(Batch& batch, std::vector<ReceivedDescriptor>& requests, std::vector<vpr_msgs::msg::Answer>& answers);
  vpr_msgs::msg::Answer Remove(const vpr_msgs::msg::Command& request, vpr_msgs::msg::Answer answer,
                               const std::string& who);

  const VocabularyIdentity vocabulary_;
  const ReferenceDatabase& database_;
  DatabaseWriter& writer_;
  HandlerOptions options_;
  std::unique_ptr<QueryDecider> decider_;
  LogLimiter refused_sample_log_{10, std::chrono::seconds(10)};
  LogLimiter unavailable_log_{1, std::chrono::seconds(60)};
  std::atomic<uint64_t> queries_{0};
  std::atomic<uint64_t> enrolments_{0};
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> not_mine_{0};
  std::atomic<uint64_t> duplicates_{0};
  std::atomic<uint64_t> refused_samples_{0};
};

// Milliseconds from `start` to now.
float MillisecondsSince(Clock::time_point start);

}  // namespace vpr::matcher
