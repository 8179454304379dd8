// Answers that have arrived for a client's outstanding requests, by sequence number: the receive
// thread delivers, callers wait for the one they sent. With sharded matchers (docs/dds.md,
// "Sharding") one request may get an answer from every shard; the mailbox collects them.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "Answer.h"

namespace vpr::client {

// What a request expects back.
struct Expectation {
  enum class Request { kEnrolment, kQuery, kMap, kCommand };
  // Enrolments (and any descriptor that is not a query or map): one answer, from the shard that owns
  // it. Queries, maps and commands: one from every shard.
  Request request = Request::kEnrolment;
  uint32_t shards = 0;  // every-shard requests: how many; 0 = the shard_count of the first answer
  int k = 0;            // queries and maps: the k asked for (0 = the matchers' --top-k); used by the merge
  bool every_shard() const { return request != Request::kEnrolment; }
};

// The answers one request got: the first of each shard (by Answer::shard_index), in arrival order.
struct Collected {
  Expectation expectation;
  std::vector<vpr_msgs::msg::Answer> answers;
  uint32_t shard_count = 0;  // shards expected: given, or learned from the first answer (0 read as 1)
  bool complete = false;     // one answer (enrolment), or one from every shard in [0, shard_count)
};

// Only answers to sequence numbers announced with Expect are kept, and only the first of each shard
// (two unsharded matchers on one domain both answer as shard 0: the first is kept; an abandoned
// request's late answer is dropped), so the mailbox holds at most one answer per shard and request.
// Thread-safety: every method may be called from any thread.
class AnswerMailbox {
 public:
  using Deadline = std::chrono::steady_clock::time_point;

  // Before sending request `sequence_number`.
  void Expect(uint64_t sequence_number, Expectation expectation = {});
  // False when nobody expects it or its shard already answered (kept otherwise).
  bool Deliver(vpr_msgs::msg::Answer answer);
  // The answers, removed from the mailbox, once complete or at the deadline (then possibly only some
  // shards'); nullopt when none arrived by the deadline. The request is forgotten either way (a
  // later answer to it is dropped).
  std::optional<Collected> Wait(uint64_t sequence_number, Deadline deadline);
  // The answers if complete (removed), else nullopt and the request stays expected.
  std::optional<Collected> TryTake(uint64_t sequence_number);
  // Stops expecting it (a request whose send failed).
  void Forget(uint64_t sequence_number);
  // Requests expected and not yet collected.
  size_t outstanding() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<uint64_t, Collected> slots_;  // expected; filled as answers arrive
};

}  // namespace vpr::client
