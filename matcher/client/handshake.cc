// MatcherClient's handshake (docs/dds.md, "The handshake"): pings on the topics the client writes
// until every expected shard has answered, which proves that its answer writer has matched this
// client's reader, and its readers of those topics are matched with this client's writers.
#include <algorithm>

#include "matcher_client.h"

namespace vpr::client {

namespace {
// Retry period of the pings: a ping answered before the matcher's writer matched us is lost, and the
// first one usually is (the two sides match at about the same time). Pings are small and stop with
// the handshake: 25 ms (was 100 ms, which every extractor run paid once; vpr_bench_extractor).
constexpr Millis kPingPeriod{25};
}  // namespace

void MatcherClient::NoteAnswerFrom(const vpr_msgs::msg::Answer& answer, const GuidPrefix& participant) {
  // Any answer to this client proves that its writer has matched our reader (answers are volatile).
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    answered_[answer.shard_index()] = participant;
    learned_shard_count_ = std::max<uint32_t>({learned_shard_count_, 1, answer.shard_count()});
  }
  signal_.Notify(false);
}

ShardsReady MatcherClient::ReadyOn(const std::vector<RequestTopic>& topics) const {
  ShardsReady r;
  std::map<uint32_t, GuidPrefix> answered;
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    r.shard_count = options_.shards > 0 ? options_.shards : learned_shard_count_;
    answered = answered_;
  }
  for (const auto& [shard, participant] : answered) {
    if (shard >= r.shard_count) continue;
    // Its answer writer has matched our reader, and each of our writers has matched its reader.
    bool matched = true;
    for (RequestTopic t : topics) {
      const RequestWriter& w = writers_[static_cast<int>(t)];
      matched = matched && w.writer_created && w.listener->MatchedIn(participant);
    }
    if (matched) r.ready.push_back(shard);
  }
  return r;
}

ShardsReady MatcherClient::shards_ready() const { return ReadyOn(options_.topics); }

void MatcherClient::PingIfDue(const std::vector<RequestTopic>& topics) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(ready_mutex_);
    if (now < next_ping_) return;
    next_ping_ = now + kPingPeriod;
  }
  for (RequestTopic t : topics) {
    RequestWriter& w = WriterFor(t);
    if (w.listener->matched() == 0) continue;  // nobody to ping yet: its match wakes us
    // A refused write is just a lost ping: the next one follows.
    if (t == RequestTopic::kCommands) {
      vpr_msgs::msg::Command ping = CommandMessage("ping", "");
      ping.client_id(client_id_);
      ping.sequence_number(kHandshakeSequenceNumber);
      w.writer->write(&ping);
    } else {
      vpr_msgs::msg::Descriptor ping = PingMessage();
      ping.client_id(client_id_);
      ping.sequence_number(kHandshakeSequenceNumber);
      w.writer->write(&ping);
    }
  }
}

ShardsReady MatcherClient::HandshakeUntil(Deadline deadline, const std::vector<RequestTopic>& topics) {
  for (RequestTopic t : topics) WriterFor(t);  // created now: the matcher discovers them meanwhile
  auto matched_writers = [&] {
    size_t n = 0;
    for (RequestTopic t : topics) n += writers_[static_cast<int>(t)].listener->matched() > 0;
    return n;
  };
  for (;;) {
    PingIfDue(topics);
    ShardsReady r = ReadyOn(topics);
    const auto now = std::chrono::steady_clock::now();
    if (r.complete() || now >= deadline) return r;
    // Woken by answers and matches; at the latest when the next ping is due (nothing is due while no
    // matcher's reader is matched: its match wakes us).
    const size_t matched = matched_writers();
    Deadline wake = deadline;
    if (matched > 0) {
      std::lock_guard<std::mutex> lock(ready_mutex_);
      wake = std::min(deadline, std::max(next_ping_, now + Millis(1)));
    }
    const size_t ready_before = r.ready.size();
    signal_.WaitUntil(wake, [&] { return ReadyOn(topics).ready.size() != ready_before || matched_writers() != matched; });
  }
}

ShardsReady MatcherClient::Handshake(Millis timeout) {
  return HandshakeUntil(std::chrono::steady_clock::now() + timeout, options_.topics);
}

bool MatcherClient::WaitForMatcher(Millis timeout) { return Handshake(timeout).complete(); }

void MatcherClient::EnsureConnected(RequestTopic topic, Deadline deadline, Millis timeout) {
  if (!ReadyOn({topic}).ready.empty()) return;
  if (HandshakeUntil(deadline, {topic}).ready.empty()) FailNoMatcher(timeout);
}

}  // namespace vpr::client
