#include "decision/sequence_streams.h"

#include "util/check.h"

namespace vpr {

struct SequenceStreams::Stream {
  explicit Stream(const SequenceOptions& options) : matcher(options) {}
  SequenceMatcher matcher;        // pushed only by the ticket whose turn it is
  uint64_t next_ticket = 0;       // number of the next Admit
  uint64_t turn = 0;              // the ticket that may push now
  std::set<uint64_t> given_up;    // later tickets dropped unpushed, skipped when their turn comes
  uint64_t in_flight = 0;         // tickets admitted and not yet finished
  uint64_t last_used = 0;         // clock_ at its latest Admit
};

SequenceStreams::Ticket& SequenceStreams::Ticket::operator=(Ticket&& other) noexcept {
  if (this != &other) {
    Release();
    owner_ = other.owner_;
    stream_ = std::move(other.stream_);
    source_ = std::move(other.source_);
    number_ = other.number_;
    other.owner_ = nullptr;
  }
  return *this;
}

void SequenceStreams::Ticket::Release() {
  if (owner_ == nullptr) return;
  SequenceStreams* owner = owner_;
  owner_ = nullptr;
  const std::shared_ptr<Stream> stream = std::move(stream_);
  std::lock_guard<std::mutex> lock(owner->mutex_);
  if (stream->turn != number_) {
    stream->given_up.insert(number_);
    --stream->in_flight;
    return;
  }
  owner->Finish(*stream);
}

SequenceStreams::SequenceStreams(SequenceOptions options, int max_streams)
    : options_(options), max_streams_(static_cast<size_t>(max_streams)) {
  options_.Check();
  VPR_CHECK(max_streams >= 1, "sequence: at least one query stream must be kept, got ", max_streams);
}

void SequenceStreams::EvictIfFull() {
  if (streams_.size() < max_streams_) return;
  auto oldest = streams_.end();
  for (auto it = streams_.begin(); it != streams_.end(); ++it) {
    if (it->second->in_flight > 0) continue;
    if (oldest == streams_.end() || it->second->last_used < oldest->second->last_used) oldest = it;
  }
  // Every stream busy: keep them all for now (more than max_streams, until some finish).
  if (oldest != streams_.end()) streams_.erase(oldest);
}

SequenceStreams::Ticket SequenceStreams::Admit(const std::string& source) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = streams_.find(source);
  if (it == streams_.end()) {
    EvictIfFull();
    it = streams_.emplace(source, std::make_shared<Stream>(options_)).first;
  }
  Stream& s = *it->second;
  Ticket t;
  t.owner_ = this;
  t.stream_ = it->second;
  t.source_ = source;
  t.number_ = s.next_ticket++;
  ++s.in_flight;
  s.last_used = ++clock_;
  return t;
}

void SequenceStreams::Finish(Stream& stream) {
  --stream.in_flight;
  ++stream.turn;
  for (auto it = stream.given_up.begin(); it != stream.given_up.end() && *it == stream.turn;
       it = stream.given_up.erase(it))
    ++stream.turn;
  turn_.notify_all();
}

SequenceResult SequenceStreams::Push(Ticket& ticket, int64_t frame, int64_t stamp_ns, std::vector<SourceScores> scores) {
  VPR_CHECK(ticket.owner_ == this, "sequence: a query pushed without a ticket of these streams");
  const std::shared_ptr<Stream> stream = std::move(ticket.stream_);
  const uint64_t number = ticket.number_;
  ticket.owner_ = nullptr;  // used up, whatever happens below
  {
    std::unique_lock<std::mutex> lock(mutex_);
    turn_.wait(lock, [&] { return stream->turn == number; });
  }
  // Only this ticket may touch the matcher now: the push runs unlocked, beside other sources' pushes.
  try {
    SequenceResult result = stream->matcher.Push(frame, stamp_ns, std::move(scores));
    std::lock_guard<std::mutex> lock(mutex_);
    Finish(*stream);
    return result;
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    Finish(*stream);
    throw;
  }
}

size_t SequenceStreams::streams() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return streams_.size();
}

}  // namespace vpr
