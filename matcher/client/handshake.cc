// MatcherClient's handshake (docs/dds.md, "The handshake"): pings until every expected shard has
// answered, which proves that its answer writer has matched this client's reader.
#include <algorithm>

#include "matcher_client.h"

namespace vpr::client {

namespace {
// Retry period of the pings: a ping answered before the matcher's writer matched us is lost.
constexpr Millis kPingPeriod{100};
}  // namespace

void MatcherClient::NoteAnswerFrom(const vpr::msg::Answer& answer, const GuidPrefix& participant) {
  // Any answer to this client proves that its writer has matched our reader (answers are volatile).
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    answered_[answer.shard_index()] = participant;
    learned_shard_count_ = std::max<uint32_t>({learned_shard_count_, 1, answer.shard_count()});
  }
  signal_.Notify(false);
}

ShardsReady MatcherClient::shards_ready() const {
  ShardsReady r;
  std::lock_guard<std::mutex> lock(ready_mutex_);
  r.shard_count = options_.shards > 0 ? options_.shards : learned_shard_count_;
  for (const auto& [shard, participant] : answered_) {
    // Its answer writer has matched our reader, and our descriptor writer has matched its reader.
    if (shard < r.shard_count && descriptor_listener_.MatchedIn(participant)) r.ready.push_back(shard);
  }
  return r;
}

void MatcherClient::PingIfDue() {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    if (now < next_ping_ || command_listener_.matched() == 0) return;
    next_ping_ = now + kPingPeriod;
  }
  vpr::msg::Command ping = CommandMessage("ping", "");
  ping.client_id(client_id_);
  ping.sequence_number(kHandshakeSequenceNumber);
  command_writer_->write(&ping);  // a refused write is just a lost ping: the next one follows
}

ShardsReady MatcherClient::HandshakeUntil(Deadline deadline) {
  for (;;) {
    PingIfDue();
    ShardsReady r = shards_ready();
    const auto now = std::chrono::steady_clock::now();
    if (r.complete() || now >= deadline) return r;
    // Woken by answers and matches; at the latest when the next ping is due (nothing is due while no
    // matcher's command reader is matched: its match wakes us).
    const bool command_matched = command_listener_.matched() > 0;
    Deadline wake = deadline;
    if (command_matched) {
      std::lock_guard<std::mutex> lock(ready_mutex_);
      wake = std::min(deadline, std::max(next_ping_, now + Millis(1)));
    }
    const size_t ready_before = r.ready.size();
    signal_.WaitUntil(wake, [&] {
      return shards_ready().ready.size() != ready_before || command_matched != (command_listener_.matched() > 0);
    });
  }
}

ShardsReady MatcherClient::Handshake(Millis timeout) {
  return HandshakeUntil(std::chrono::steady_clock::now() + timeout);
}

bool MatcherClient::WaitForMatcher(Millis timeout) { return Handshake(timeout).complete(); }

void MatcherClient::EnsureConnected(Deadline deadline, Millis timeout) {
  if (!shards_ready().ready.empty()) return;
  if (HandshakeUntil(deadline).ready.empty()) FailNoMatcher(timeout);
}

}  // namespace vpr::client
