#include "answer_mailbox.h"

#include <algorithm>

namespace vpr::client {

namespace {

// An answer's shard count; 0 (a peer that does not fill it in) means unsharded.
uint32_t ShardCountOf(const vpr_msgs::msg::Answer& a) { return std::max<uint32_t>(1, a.shard_count()); }

bool IsComplete(const Collected& c) {
  if (!c.expectation.every_shard()) return !c.answers.empty();
  if (c.shard_count == 0) return false;
  for (uint32_t s = 0; s < c.shard_count; ++s) {
    const bool present = std::any_of(c.answers.begin(), c.answers.end(),
                                     [&](const vpr_msgs::msg::Answer& a) { return a.shard_index() == s; });
    if (!present) return false;
  }
  return true;
}

}  // namespace

void AnswerMailbox::Expect(uint64_t sequence_number, Expectation expectation) {
  Collected c;
  c.expectation = expectation;
  c.shard_count = expectation.every_shard() ? expectation.shards : 1;
  std::lock_guard<std::mutex> lock(mutex_);
  slots_[sequence_number] = std::move(c);
}

bool AnswerMailbox::Deliver(vpr_msgs::msg::Answer answer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = slots_.find(answer.sequence_number());
    if (it == slots_.end() || it->second.complete) return false;
    Collected& c = it->second;
    for (const vpr_msgs::msg::Answer& a : c.answers)
      if (a.shard_index() == answer.shard_index()) return false;
    if (c.shard_count == 0) c.shard_count = ShardCountOf(answer);
    c.answers.push_back(std::move(answer));
    c.complete = IsComplete(c);
  }
  arrived_.notify_all();
  return true;
}

std::optional<Collected> AnswerMailbox::Wait(uint64_t sequence_number, Deadline deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto it = slots_.end();
  // Looked up again on every wake-up: another waiter on the same number may have taken it.
  arrived_.wait_until(lock, deadline, [&] {
    it = slots_.find(sequence_number);
    return it == slots_.end() || it->second.complete;
  });
  if (it == slots_.end()) return std::nullopt;
  std::optional<Collected> collected;
  if (!it->second.answers.empty()) collected = std::move(it->second);
  slots_.erase(it);
  return collected;
}

std::optional<Collected> AnswerMailbox::TryTake(uint64_t sequence_number) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(sequence_number);
  if (it == slots_.end() || !it->second.complete) return std::nullopt;
  std::optional<Collected> collected = std::move(it->second);
  slots_.erase(it);
  return collected;
}

void AnswerMailbox::Forget(uint64_t sequence_number) {
  std::lock_guard<std::mutex> lock(mutex_);
  slots_.erase(sequence_number);
}

size_t AnswerMailbox::outstanding() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return slots_.size();
}

}  // namespace vpr::client
