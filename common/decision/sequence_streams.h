// Sequence matching for a service: one SequenceMatcher per query source, fed by queries that are
// decided on several threads at once. A source's matcher must see its queries in the order they
// arrived (a query out of order restarts the sequence), so each query first takes a ticket in
// arrival order (Admit, on the thread that receives them) and its push waits for the tickets before
// it (Push, on any thread). Different sources never wait for each other.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "decision/sequence_matcher.h"

namespace vpr {

// Thread-safety: every method may be called from any thread. Admit calls for one source must come
// in the order its queries are to be pushed; Push for a ticket waits until every earlier ticket of
// its source was pushed or dropped. A ticket dropped unpushed (its query failed, or was never
// decided) passes its turn on, so a stream never stalls on it.
class SequenceStreams {
 public:
  struct Stream;

  // A query's place in its source's stream. Move-only; destroying one unpushed gives up its turn.
  class Ticket {
   public:
    Ticket() = default;
    Ticket(Ticket&& other) noexcept { *this = std::move(other); }
    Ticket& operator=(Ticket&& other) noexcept;
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    ~Ticket() { Release(); }

    bool valid() const { return owner_ != nullptr; }
    const std::string& source() const { return source_; }

   private:
    friend class SequenceStreams;
    void Release();
    SequenceStreams* owner_ = nullptr;
    std::shared_ptr<Stream> stream_;
    std::string source_;
    uint64_t number_ = 0;
  };

  // `max_streams`: sources whose history is kept; when a new source arrives beyond it, the least
  // recently used stream with no query in flight is forgotten (its next query restarts). >= 1.
  SequenceStreams(SequenceOptions options, int max_streams);

  Ticket Admit(const std::string& source);
  // SequenceMatcher::Push for the ticket's source, once its turn has come; the ticket is used up
  // (also when the push throws: the stream moves on to the next ticket).
  SequenceResult Push(Ticket& ticket, int64_t frame, int64_t stamp_ns, std::vector<SourceScores> scores);

  const SequenceOptions& options() const { return options_; }
  size_t streams() const;  // sources with a stream now

 private:
  void Finish(Stream& stream);  // mutex_ held: the turn of the ticket whose turn it was is over
  void EvictIfFull();                            // mutex_ held

  const SequenceOptions options_;
  const size_t max_streams_;
  mutable std::mutex mutex_;
  std::condition_variable turn_;  // a stream's turn moved on
  std::unordered_map<std::string, std::shared_ptr<Stream>> streams_;
  uint64_t clock_ = 0;  // admissions so far: the streams' recency
};

}  // namespace vpr
