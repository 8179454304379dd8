// Answers that have arrived for a client's outstanding requests, by sequence number: the receive
// thread delivers, callers wait for the one they sent.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>

#include "Answer.h"

namespace vpr::client {

// Only answers to sequence numbers announced with Expect are kept, and only the first of each (a
// second matcher on the domain answers too; an abandoned request's late answer is dropped), so the
// mailbox holds at most one answer per outstanding request.
// Thread-safety: every method may be called from any thread.
class AnswerMailbox {
 public:
  using Deadline = std::chrono::steady_clock::time_point;

  // Before sending request `sequence_number`.
  void Expect(uint64_t sequence_number);
  // False when nobody expects it (kept otherwise).
  bool Deliver(vpr::msg::Answer answer);
  // The answer, removed from the mailbox; nullopt at the deadline, and the request is then forgotten
  // (its answer, should it still come, is dropped).
  std::optional<vpr::msg::Answer> Wait(uint64_t sequence_number, Deadline deadline);
  // The answer if it has arrived (removed), else nullopt and the request stays expected.
  std::optional<vpr::msg::Answer> TryTake(uint64_t sequence_number);
  // Stops expecting it (a request whose send failed).
  void Forget(uint64_t sequence_number);
  // Requests expected and not yet collected.
  size_t outstanding() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<uint64_t, std::optional<vpr::msg::Answer>> slots_;  // expected; filled once answered
};

}  // namespace vpr::client
