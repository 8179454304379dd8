// A confirmed sender's requests (vpr-extractor's, `vpr enrol`'s) between its producer and the
// matcher's answers (docs/dds.md, "Extractor: acknowledgement and retries"). Every encoded frame is
// handed over as its wire message; one thread
// sends it through the MatcherClient and keeps it until the matcher's own answer for it arrives
// (ANSWER_ENROLLED after the journal write, ANSWER_ERROR, a query's matches). Only that answer
// resolves a frame: a DDS acknowledgement says nothing about the journal.
//
// A matcher that disappears: while no matcher completes the client's handshake nothing is sent
// (requests wait); once one does, a request unanswered for resend_after is sent again, but only
// after a probe (a PING sent later than the request) has been answered, which shows that a matcher
// is answering now and yet not this request (so a paused matcher, which answers nothing, is not
// flooded with copies). Enrolments carry an idempotency key, so a copy of a stored one is answered
// with the existing id. Bounded memory: at most max_in_flight requests are held; Submit waits for
// room (the pipeline, then the inputs' queue, wait behind it).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "Answer.h"
#include "Descriptor.h"
#include "delivery_report.h"
#include "matcher_client.h"

namespace vpr::client {

struct DeliveryOptions {
  int max_in_flight = 128;     // requests held until answered, at most (--max-in-flight); Submit waits beyond
  int resend_after_ms = 2000;  // an unanswered request is sent again after this long (--resend-after-ms)
  // The client writes enrolments (probes go there); false: queries only, re-sent without a probe.
  bool probe_on_enrolments = true;
  // > 0: once requests have been held this long with no answer arriving (Stalled), the window acts as
  // if FinishBy(now) had been called (`vpr enrol --timeout-ms`); 0: only the caller's FinishBy ends it.
  int give_up_after_ms = 0;

  void Check() const;  // throws vpr::Error naming the flag
};

class DeliveryWindow {
 public:
  using Clock = std::chrono::steady_clock;
  // Called once per frame, on the window's thread, when its fate is known: with the answer that
  // resolved it (nullptr when unconfirmed).
  using Resolved = std::function<void(const FrameOutcome& outcome, const vpr_msgs::msg::Answer* answer)>;

  DeliveryWindow(MatcherClient& client, DeliveryOptions options, Resolved resolved);
  ~DeliveryWindow();  // stops the thread; what is still held is dropped unreported (Drain first)
  DeliveryWindow(const DeliveryWindow&) = delete;
  DeliveryWindow& operator=(const DeliveryWindow&) = delete;

  // Hands one frame's request over; thread-safe. Waits while max_in_flight are held, until there is
  // room or the FinishBy deadline passes (then false, with `error` saying so: the frame was not sent).
  bool Submit(const FrameInfo& info, vpr_msgs::msg::Descriptor message, std::string* error);
  // From now on nothing waits past `deadline`: Submit gives up, Drain resolves what is left.
  void FinishBy(Clock::time_point deadline);
  // Waits until every request handed over is answered, or the FinishBy deadline (or the give-up
  // time); then resolves each one left as unconfirmed, and returns, once every Resolved callback has
  // returned, how many were.
  size_t Drain();

  size_t in_flight() const;
  // How long requests have been held with no answer arriving (0 while none is held).
  Clock::duration Stalled() const;
  uint64_t sent() const { return sent_; }      // samples written, re-sends included
  uint64_t resent() const { return resent_; }  // re-sends alone

 private:
  struct Entry {
    FrameInfo info;
    vpr_msgs::msg::Descriptor message;
    std::vector<uint64_t> sequence_numbers;  // one per send, the first first
    Clock::time_point first_sent{};  // the answer's latency is counted from here
    Clock::time_point last_sent{};
    bool queued = true;  // waiting in unsent_ to be sent (again)
  };
  void Loop();
  void SendQueued();
  void TakeAnswers();
  void ProbeAndResend();
  // Resolves entry `id` (removed) by `answer` to request `sequence_number`, or as unconfirmed.
  // Called with `lock` held; releases it while reporting.
  void Resolve(uint64_t id, const vpr_msgs::msg::Answer* answer, uint64_t sequence_number,
               std::unique_lock<std::mutex>& lock);
  std::string UnconfirmedReason(const Entry& e) const;

  MatcherClient& client_;
  const DeliveryOptions options_;
  const Resolved resolved_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;  // an entry added or resolved, the deadline set, stopping
  std::map<uint64_t, Entry> entries_;  // by submission id
  std::map<uint64_t, uint64_t> by_sequence_;  // sequence number -> submission id
  std::deque<uint64_t> unsent_;               // submission ids to send
  uint64_t next_id_ = 1;
  Clock::time_point last_progress_{};  // the last answer, or the window becoming non-empty
  bool has_deadline_ = false;
  Clock::time_point deadline_{};
  bool stopping_ = false;
  // The probe in flight (0: none) and when it was sent.
  uint64_t probe_ = 0;
  Clock::time_point probe_sent_{};
  std::string last_send_error_;
  size_t unconfirmed_ = 0;  // resolved as unconfirmed, so far
  size_t resolving_ = 0;    // removed from entries_, its Resolved callback still running (Drain waits)
  std::atomic<uint64_t> sent_{0}, resent_{0};
  std::thread thread_;
};

}  // namespace vpr::client
