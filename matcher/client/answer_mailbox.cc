#include "answer_mailbox.h"

namespace vpr::client {

void AnswerMailbox::Expect(uint64_t sequence_number) {
  std::lock_guard<std::mutex> lock(mutex_);
  slots_.emplace(sequence_number, std::nullopt);
}

bool AnswerMailbox::Deliver(vpr::msg::Answer answer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = slots_.find(answer.sequence_number());
    if (it == slots_.end() || it->second.has_value()) return false;
    it->second = std::move(answer);
  }
  arrived_.notify_all();
  return true;
}

std::optional<vpr::msg::Answer> AnswerMailbox::Wait(uint64_t sequence_number, Deadline deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto it = slots_.end();
  // Looked up again on every wake-up: another waiter on the same number may have taken it.
  arrived_.wait_until(lock, deadline, [&] {
    it = slots_.find(sequence_number);
    return it == slots_.end() || it->second.has_value();
  });
  if (it == slots_.end()) return std::nullopt;
  std::optional<vpr::msg::Answer> answer = std::move(it->second);
  slots_.erase(it);
  return answer;
}

std::optional<vpr::msg::Answer> AnswerMailbox::TryTake(uint64_t sequence_number) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(sequence_number);
  if (it == slots_.end() || !it->second.has_value()) return std::nullopt;
  std::optional<vpr::msg::Answer> answer = std::move(it->second);
  slots_.erase(it);
  return answer;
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
