#include "delivery_window.h"

#include "request_wire.h"
#include "util/check.h"

namespace vpr::client {

namespace {

using Millis = std::chrono::milliseconds;
// How often the window's thread looks for answers when nothing wakes it.
constexpr Millis kPollPeriod{10};

// The outcome an answer gives the frame whose request `sequence_number` (of `sent`, first first) it answers.
FrameOutcome OutcomeOf(const FrameInfo& info, const std::vector<uint64_t>& sent, uint64_t sequence_number,
                       const vpr_msgs::msg::Answer& answer) {
  FrameOutcome o;
  o.frame = info;
  o.attempts = static_cast<int>(sent.size());
  switch (answer.kind()) {
    case vpr_msgs::msg::ANSWER_ENROLLED:
      // A duplicate answer to a re-send is most likely this run's own first try, stored unanswered.
      o.outcome = answer.duplicate() && sequence_number == sent.front() ? Outcome::kDuplicate : Outcome::kStored;
      break;
    case vpr_msgs::msg::ANSWER_MATCHES:
      o.outcome = Outcome::kAnswered;
      break;
    case vpr_msgs::msg::ANSWER_MAPPED:
      o.outcome = Outcome::kAnswered;
      o.enrolled = answer.enrolled();
      break;
    case vpr_msgs::msg::ANSWER_ERROR:
      o.outcome = Outcome::kRejected;
      o.reason = answer.error().empty() ? "the matcher answered ANSWER_ERROR without a reason" : answer.error();
      break;
    default:
      o.outcome = Outcome::kRejected;
      o.reason = "unexpected answer kind " + AnswerKindName(answer.kind());
  }
  return o;
}

}  // namespace

void DeliveryOptions::Check() const {
  VPR_CHECK(max_in_flight >= 1, "--max-in-flight must be >= 1, got ", max_in_flight);
  VPR_CHECK(resend_after_ms >= 1, "--resend-after-ms must be >= 1, got ", resend_after_ms);
  VPR_CHECK(give_up_after_ms >= 0, "the delivery window's give-up time must be >= 0 ms, got ", give_up_after_ms);
}

DeliveryWindow::DeliveryWindow(vpr::client::MatcherClient& client, DeliveryOptions options, Resolved resolved)
    : client_(client), options_(options), resolved_(std::move(resolved)) {
  options_.Check();
  thread_ = std::thread(&DeliveryWindow::Loop, this);
}

DeliveryWindow::~DeliveryWindow() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool DeliveryWindow::Submit(const FrameInfo& info, vpr_msgs::msg::Descriptor message, std::string* error) {
  std::unique_lock<std::mutex> lock(mutex_);
  const size_t max = static_cast<size_t>(options_.max_in_flight);
  auto room = [&] { return stopping_ || entries_.size() < max; };
  while (!room()) {
    if (!has_deadline_) {
      changed_.wait(lock);
    } else if (changed_.wait_until(lock, deadline_) == std::cv_status::timeout) {
      break;
    }
  }
  if (!room() || stopping_) {
    *error = detail::Concat("not sent: ", max, " requests were still unanswered at the finish deadline "
                            "(--max-in-flight; is the matcher running?)");
    return false;
  }
  Entry e;
  e.info = info;
  e.message = std::move(message);
  const uint64_t id = next_id_++;
  if (entries_.empty()) last_progress_ = Clock::now();
  entries_.emplace(id, std::move(e));
  unsent_.push_back(id);
  lock.unlock();
  changed_.notify_all();
  return true;
}

void DeliveryWindow::FinishBy(Clock::time_point deadline) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    has_deadline_ = true;
    deadline_ = deadline;
  }
  changed_.notify_all();
}

size_t DeliveryWindow::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  VPR_CHECK(has_deadline_ || options_.give_up_after_ms > 0, "DeliveryWindow::Drain needs FinishBy first");
  const size_t before = unconfirmed_;
  changed_.wait(lock, [&] { return (entries_.empty() && resolving_ == 0) || stopping_; });
  return unconfirmed_ - before;
}

size_t DeliveryWindow::in_flight() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

DeliveryWindow::Clock::duration DeliveryWindow::Stalled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.empty() ? Clock::duration::zero() : Clock::now() - last_progress_;
}

void DeliveryWindow::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    const size_t queued = unsent_.size();
    changed_.wait_for(lock, kPollPeriod, [&] { return stopping_ || unsent_.size() > queued; });
    if (stopping_) break;
    lock.unlock();
    SendQueued();
    TakeAnswers();
    ProbeAndResend();
    lock.lock();
    const auto now = Clock::now();
    if (options_.give_up_after_ms > 0 && !entries_.empty() && (!has_deadline_ || deadline_ > now) &&
        now - last_progress_ >= Millis(options_.give_up_after_ms)) {
      has_deadline_ = true;  // the matcher went silent: Submit gives up, what is held is unconfirmed
      deadline_ = now;
      changed_.notify_all();
    }
    if (has_deadline_ && Clock::now() >= deadline_) {
      while (!entries_.empty()) Resolve(entries_.begin()->first, nullptr, 0, lock);
    }
  }
}

void DeliveryWindow::SendQueued() {
  for (;;) {
    uint64_t id = 0;
    vpr_msgs::msg::Descriptor message;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A write to a matcher that died unnoticed may block (max_blocking_time): past the deadline
      // the loop resolves what is left instead.
      if (has_deadline_ && Clock::now() >= deadline_) return;
      while (!unsent_.empty() && !entries_.count(unsent_.front())) unsent_.pop_front();
      if (unsent_.empty()) return;
      id = unsent_.front();
      message = entries_.at(id).message;
    }
    uint64_t sequence_number = 0;
    // Asked before the send: the handshake may complete between a refused send and a later look,
    // and a frame refused for want of a matcher must wait, not fail.
    const bool was_ready = !client_.shards_ready().ready.empty();
    try {
      sequence_number = client_.SendDescriptor(std::move(message), Millis(0));
    } catch (const Error& e) {
      std::unique_lock<std::mutex> lock(mutex_);
      last_send_error_ = e.what();
      // No matcher ready: wait for the handshake (retried every turn). Ready, and still refused:
      // this request cannot be sent (a wire bound, a writer blocked for 10 s).
      if (!was_ready || client_.shards_ready().ready.empty()) return;
      Entry& entry = entries_.at(id);
      FrameOutcome o;
      o.frame = entry.info;
      o.outcome = Outcome::kFailed;
      o.attempts = static_cast<int>(entry.sequence_numbers.size());
      o.reason = e.what();
      for (uint64_t s : entry.sequence_numbers) by_sequence_.erase(s);
      entries_.erase(id);
      unsent_.pop_front();
      ++resolving_;
      lock.unlock();
      resolved_(o, nullptr);
      lock.lock();
      --resolving_;
      lock.unlock();
      changed_.notify_all();
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    unsent_.pop_front();
    Entry& entry = entries_.at(id);
    if (!entry.sequence_numbers.empty()) ++resent_;
    ++sent_;
    entry.sequence_numbers.push_back(sequence_number);
    entry.last_sent = Clock::now();
    if (entry.sequence_numbers.size() == 1) entry.first_sent = entry.last_sent;
    entry.queued = false;
    by_sequence_[sequence_number] = id;
  }
}

void DeliveryWindow::TakeAnswers() {
  std::vector<uint64_t> waiting;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [sequence_number, id] : by_sequence_) waiting.push_back(sequence_number);
  }
  for (uint64_t sequence_number : waiting) {
    std::optional<vpr_msgs::msg::Answer> answer;
    std::string merge_error;
    try {
      answer = client_.TryTakeAnswer(sequence_number);
    } catch (const Error& e) {  // shards' answers that cannot be combined
      merge_error = e.what();
      answer = vpr_msgs::msg::Answer();
      answer->kind(vpr_msgs::msg::ANSWER_ERROR);
      answer->error(merge_error);
    }
    if (!answer) continue;
    std::unique_lock<std::mutex> lock(mutex_);
    const auto it = by_sequence_.find(sequence_number);
    if (it != by_sequence_.end()) Resolve(it->second, &*answer, sequence_number, lock);
  }
}

void DeliveryWindow::ProbeAndResend() {
  const auto now = Clock::now();
  const auto after = Millis(options_.resend_after_ms);
  // Marks every request sent before `before` and still unanswered for sending again.
  auto requeue_sent_before = [&](Clock::time_point before) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, e] : entries_) {
      if (e.queued || e.last_sent > before) continue;
      e.queued = true;
      unsent_.push_back(id);
    }
  };
  bool stale = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, e] : entries_) stale |= !e.queued && now - e.last_sent >= after;
  }
  if (!options_.probe_on_enrolments) {
    // Queries only: a repeated query is harmless, so no probe; only while a matcher is ready.
    if (stale && client_.WaitForMatcher(Millis(0))) requeue_sent_before(now - after);
    return;
  }
  if (probe_ != 0) {
    std::optional<vpr_msgs::msg::Answer> answer;
    try {
      answer = client_.TryTakeAnswer(probe_);
    } catch (const Error&) {
      answer = vpr_msgs::msg::Answer();
    }
    if (answer) {
      // A matcher answers now: what it has not answered although sent well before the probe is lost.
      requeue_sent_before(probe_sent_ - after);
      probe_ = 0;
    } else if (now - probe_sent_ >= after) {
      try {
        client_.WaitAnswers(probe_, Millis(0));  // forgets it
      } catch (const Error&) {
      }
      probe_ = 0;
    }
    return;
  }
  if (!stale) return;
  try {
    probe_ = client_.SendDescriptor(PingMessage(), Millis(0));
    probe_sent_ = now;
  } catch (const Error&) {  // no matcher ready: the handshake goes on at the next send
    probe_ = 0;
  }
}

std::string DeliveryWindow::UnconfirmedReason(const Entry& e) const {
  if (e.sequence_numbers.empty() && !client_.shards_ready().ready.empty())
    return "never sent: the matcher stopped answering before its turn came (finish deadline)";
  if (e.sequence_numbers.empty())
    return "never sent: no matcher completed the handshake by the finish deadline" +
           (last_send_error_.empty() ? std::string() : " (" + last_send_error_ + ")");
  return "sent, but no answer from the matcher by the finish deadline (--finish-timeout-ms)";
}

void DeliveryWindow::Resolve(uint64_t id, const vpr_msgs::msg::Answer* answer, uint64_t sequence_number,
                             std::unique_lock<std::mutex>& lock) {
  Entry e = std::move(entries_.at(id));
  entries_.erase(id);
  if (answer) last_progress_ = Clock::now();
  for (uint64_t s : e.sequence_numbers) by_sequence_.erase(s);
  FrameOutcome o;
  if (answer) {
    o = OutcomeOf(e.info, e.sequence_numbers, sequence_number, *answer);
    o.seconds_to_answer = std::chrono::duration<double>(Clock::now() - e.first_sent).count();
  } else {
    o.frame = e.info;
    o.outcome = Outcome::kUnconfirmed;
    o.attempts = static_cast<int>(e.sequence_numbers.size());
    o.reason = UnconfirmedReason(e);
    ++unconfirmed_;
  }
  ++resolving_;
  lock.unlock();
  resolved_(o, answer);
  // The other copies' answers, if they come, are dropped by the client.
  for (uint64_t s : e.sequence_numbers) {
    if (s == sequence_number) continue;
    try {
      client_.WaitAnswers(s, Millis(0));
    } catch (const Error&) {
    }
  }
  lock.lock();
  --resolving_;
  changed_.notify_all();
}

}  // namespace vpr::client
