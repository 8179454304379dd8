// The reference database as an inverted file over visual words: for each word, one contiguous
// block of the residual rows of the references holding it (db/word_block.h). A Region-VLAD
// descriptor fills ~22 of 128 words, so a query touches ~22/128 of the rows a dense V x K store
// would, and its score against every reference is still the exact dense V x K dot product the paper
// ranks places by: words absent from either side contribute zero.
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

#include "db/reference_database.h"
#include "db/source_table.h"
#include "db/word_block.h"
#include "db/writer_priority_mutex.h"

namespace vpr {

// Search: the slots are split into one range per thread (one range when the work is small); each
// thread adds, for every query word u in ascending order, the dot products of its range's rows of
// block u to their slots' scores, then keeps the top k of its eligible slots; the ranges' top-k
// lists are merged (details and measurements: docs/scoring.md, "Layout"). Removal marks the slot dead (a tombstone: its rows are still
// scanned but never returned) and compacts all blocks once a quarter of the slots are dead, keeping
// row order, so a compacted store holds exactly the layout of a fresh one built from the survivors.
//
// Thread-safety: all methods may be called concurrently; searches and reads share a readers-writer
// lock, Add/Restore/Remove take it exclusively (validation runs before locking) and, once waiting,
// go ahead of searches that arrive after them (db/writer_priority_mutex.h).
class InvertedWordStore final : public ReferenceDatabase {
 public:
  explicit InvertedWordStore(const DatabaseOptions& options);

  const std::string& vocabulary_id() const override { return options_.vocabulary_id; }
  int V() const override { return options_.V; }
  int K() const override { return options_.K; }

  ReferenceId Add(const ReferenceInfo& info, const VladDescriptor& descriptor) override;
  std::vector<Match> Search(const VladDescriptor& query, const SearchParams& params) const override;
  std::vector<Match> SearchAndScoreAll(const VladDescriptor& query, const SearchParams& params,
                                       ScoresBySource* all) const override;
  bool Remove(ReferenceId id) override;
  size_t RemoveSource(const std::string& source) override;

  size_t size() const override;
  DatabaseMemory Memory() const override;
  bool GetInfo(ReferenceId id, ReferenceInfo* info) const override;
  ReferenceId FindKey(const std::string& key) const override;
  bool GetDescriptor(ReferenceId id, VladDescriptor* descriptor) const override;
  std::vector<ReferenceId> Ids() const override;
  ReferenceId next_id() const override;
  void Restore(const ReferenceInfo& info, const VladDescriptor& descriptor) override;
  void RaiseNextId(ReferenceId id) override;
  ReferenceId VisitAll(const Visitor& visit) const override;

  // Bytes held for descriptors and bookkeeping (allocated capacity, strings included): Memory().total_bytes.
  size_t memory_bytes() const;
  // Removed references whose rows still wait for compaction.
  size_t dead_slots() const;

 private:
  struct Slot {
    ReferenceInfo info;
    std::vector<WordId> words;
  };

  // Throws naming `what` ("add", "query", ...) unless the descriptor fits this store.
  void CheckDescriptor(const VladDescriptor& descriptor, const char* what) const;
  // Stores a validated entry under its info.id (exclusive lock held): all-or-nothing.
  void Insert(ReferenceInfo info, const VladDescriptor& descriptor);
  void MarkDead(SlotIndex slot);
  void CompactIfNeeded();
  size_t MemoryBytesLocked() const;  // shared lock held
  void DescriptorOf(SlotIndex slot, VladDescriptor* into) const;  // reusing `into`'s memory
  // Adds the query's dot product with every slot in [first, last) (dead ones too) to scores[slot].
  void ScoreSlots(const VladDescriptor& query, SlotIndex first, SlotIndex last, float* scores) const;
  // Search, and with `all` the rows of SearchAndScoreAll.
  std::vector<Match> SearchImpl(const VladDescriptor& query, const SearchParams& params, ScoresBySource* all) const;
  // The rows of SearchAndScoreAll from every slot's score (NaN: not eligible); shared lock held.
  void GroupBySource(const std::vector<float>& scores, ScoresBySource* all) const;

  const DatabaseOptions options_;
  const int threads_;  // resolved: >= 1

  mutable WriterPriorityMutex mutex_;
  std::vector<WordBlock> blocks_;            // V blocks, indexed by word
  std::vector<Slot> slots_;                  // insertion order; renumbered by compaction
  // What a search reads of every slot, kept apart from `slots_` (strings, words) so that the pass
  // over all slots streams 24 bytes each: the id, the frame (for the rows of SearchAndScoreAll) and
  // the source (kDeadSource for a tombstone).
  struct SlotKey {
    ReferenceId id;
    int64_t frame;
    SourceIndex source;
  };
  std::vector<SlotKey> slot_keys_;
  std::unordered_map<ReferenceId, SlotIndex> slot_of_id_;  // live references only
  std::unordered_multimap<std::string, ReferenceId> ids_of_key_;  // live references only
  SourceTable sources_;
  size_t dead_ = 0;
  uint64_t signature_bytes_ = 0;  // of the live slots' infos (a dead slot's info is freed at once)
  ReferenceId next_id_ = 1;

  static constexpr SourceIndex kDeadSource = -1;
};

}  // namespace vpr
