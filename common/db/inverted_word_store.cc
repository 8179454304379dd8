#include "db/inverted_word_store.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "util/check.h"

namespace vpr {

namespace {

// A store compacts once this fraction of its slots are tombstones: dead rows cost at most a third
// more scanning, and each compaction (a copy of every block) is paid for by many removals.
constexpr size_t kCompactWhenDeadOutOf = 4;  // dead * 4 >= slots

// Heap bytes of a string (short ones live inside the object, counted with it).
size_t HeapBytes(const std::string& s) { return s.capacity() > 15 ? s.capacity() + 1 : 0; }

int ResolveThreads(const DatabaseOptions& options) {
  options.Check();
  if (options.threads > 0) return options.threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

InvertedWordStore::InvertedWordStore(const DatabaseOptions& options)
    : options_(options), threads_(ResolveThreads(options)), blocks_(options.V, WordBlock(options.K, options.half_precision)) {}

void InvertedWordStore::CheckDescriptor(const VladDescriptor& d, const char* what) const {
  VPR_CHECK(d.V == V() && d.K == K(), "reference database (vocabulary '", vocabulary_id(), "'): ", what,
            ": descriptor of shape V=", d.V, " K=", d.K, ", the database holds V=", V(), " K=", K(),
            " (encoded with another vocabulary or network layer?)");
  try {
    d.Validate();
  } catch (const Error& e) {
    Fail("reference database: ", what, ": invalid descriptor: ", e.what());
  }
  if (options_.half_precision) {
    for (float v : d.values)
      VPR_CHECK(std::abs(v) <= kMaxHalf, "reference database: ", what, ": value ", v,
                " does not fit half precision (|v| <= 65504); normalise the descriptor or use a float database");
  }
}

void InvertedWordStore::Insert(ReferenceInfo info, const VladDescriptor& d) {
  VPR_CHECK(slots_.size() < kDeadSlot, "reference database: full (", slots_.size(), " slots)");
  // Everything that can throw (allocation) happens before the first change, so a failed insert
  // leaves the store as it was.
  const SourceIndex source = sources_.Intern(info.source);  // an unused name left behind is harmless
  const ReferenceId id = info.id;
  if (info.key.empty()) info.key = DefaultReferenceKey(info.source, info.frame);
  std::string key = info.key;
  Slot slot{std::move(info), d.words};
  for (WordId u : d.words) blocks_[u].ReserveOneMore();
  // Geometric growth: reserve(size + 1) would reallocate (and move every slot) on each insert.
  auto make_room = [](auto& v) {
    if (v.size() == v.capacity()) v.reserve(std::max<size_t>(64, 2 * v.capacity()));
  };
  make_room(slots_);
  make_room(slot_keys_);
  const auto index = static_cast<SlotIndex>(slots_.size());
  slot_of_id_.emplace(id, index);
  try {
    ids_of_key_.emplace(std::move(key), id);
  } catch (...) {
    slot_of_id_.erase(id);
    throw;
  }
  // No allocation from here on.
  for (size_t i = 0; i < d.words.size(); ++i) blocks_[d.words[i]].Append(index, &d.values[i * K()]);
  slots_.push_back(std::move(slot));
  slot_keys_.push_back(SlotKey{id, slots_.back().info.frame, source});
  signature_bytes_ += slots_.back().info.regions.bytes();
}

ReferenceId InvertedWordStore::Add(const ReferenceInfo& info, const VladDescriptor& descriptor) {
  CheckReferenceInfo(info, "reference database");
  CheckDescriptor(descriptor, "add");
  std::unique_lock<WriterPriorityMutex> lock(mutex_);
  VPR_CHECK(next_id_ < UINT64_MAX, "reference database: reference ids exhausted");
  ReferenceInfo stored = info;
  stored.id = next_id_;
  Insert(std::move(stored), descriptor);
  return next_id_++;
}

void InvertedWordStore::Restore(const ReferenceInfo& info, const VladDescriptor& descriptor) {
  CheckReferenceInfo(info, "reference database");
  CheckDescriptor(descriptor, "restore");
  VPR_CHECK(info.id != 0 && info.id != UINT64_MAX, "reference database: restore: invalid reference id ", info.id);
  std::unique_lock<WriterPriorityMutex> lock(mutex_);
  VPR_CHECK(slot_of_id_.count(info.id) == 0, "reference database: restore: reference id ", info.id,
            " is already present");
  Insert(info, descriptor);
  next_id_ = std::max(next_id_, info.id + 1);
}

void InvertedWordStore::RaiseNextId(ReferenceId id) {
  std::unique_lock<WriterPriorityMutex> lock(mutex_);
  next_id_ = std::max(next_id_, id);
}

void InvertedWordStore::MarkDead(SlotIndex slot) {
  const ReferenceInfo& info = slots_[slot].info;
  auto [first, last] = ids_of_key_.equal_range(info.key);
  for (auto it = first; it != last; ++it) {
    if (it->second == info.id) {
      ids_of_key_.erase(it);
      break;
    }
  }
  slot_of_id_.erase(info.id);
  signature_bytes_ -= info.regions.bytes();
  slots_[slot] = Slot{};  // free its strings now; its rows go at the next compaction
  slot_keys_[slot].source = kDeadSource;
  ++dead_;
}

void InvertedWordStore::CompactIfNeeded() {
  if (dead_ == 0 || dead_ * kCompactWhenDeadOutOf < slots_.size()) return;
  std::vector<SlotIndex> new_slot(slots_.size(), kDeadSlot);
  SlotIndex kept = 0;
  for (SlotIndex s = 0; s < slots_.size(); ++s) {
    if (slot_keys_[s].source == kDeadSource) continue;
    new_slot[s] = kept;
    if (kept != s) {
      slots_[kept] = std::move(slots_[s]);
      slot_keys_[kept] = slot_keys_[s];
    }
    slot_of_id_[slots_[kept].info.id] = kept;
    ++kept;
  }
  slots_.resize(kept);
  slot_keys_.resize(kept);
  for (WordBlock& block : blocks_) block.Compact(new_slot);
  dead_ = 0;
}

bool InvertedWordStore::Remove(ReferenceId id) {
  std::unique_lock<WriterPriorityMutex> lock(mutex_);
  const auto it = slot_of_id_.find(id);
  if (it == slot_of_id_.end()) return false;
  MarkDead(it->second);
  CompactIfNeeded();
  return true;
}

size_t InvertedWordStore::RemoveSource(const std::string& source) {
  std::unique_lock<WriterPriorityMutex> lock(mutex_);
  const SourceIndex index = sources_.Find(source);
  if (index < 0) return 0;
  size_t removed = 0;
  for (SlotIndex s = 0; s < slots_.size(); ++s) {
    if (slot_keys_[s].source != index) continue;
    MarkDead(s);
    ++removed;
  }
  CompactIfNeeded();
  return removed;
}

size_t InvertedWordStore::size() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  return slot_of_id_.size();
}

bool InvertedWordStore::GetInfo(ReferenceId id, ReferenceInfo* info) const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  const auto it = slot_of_id_.find(id);
  if (it == slot_of_id_.end()) return false;
  *info = slots_[it->second].info;
  return true;
}

ReferenceId InvertedWordStore::FindKey(const std::string& key) const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  ReferenceId lowest = 0;
  auto [first, last] = ids_of_key_.equal_range(key);
  for (auto it = first; it != last; ++it)
    if (lowest == 0 || it->second < lowest) lowest = it->second;
  return lowest;
}

void InvertedWordStore::DescriptorOf(SlotIndex slot, VladDescriptor* d) const {
  d->V = V();
  d->K = K();
  d->words = slots_[slot].words;  // assign: reuses d's capacity
  const size_t K = static_cast<size_t>(this->K());
  d->values.resize(d->words.size() * K);
  for (size_t i = 0; i < d->words.size(); ++i) {
    const WordBlock& block = blocks_[d->words[i]];
    block.CopyRow(block.FindRow(slot), d->values.data() + i * K);
  }
}

bool InvertedWordStore::GetDescriptor(ReferenceId id, VladDescriptor* descriptor) const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  const auto it = slot_of_id_.find(id);
  if (it == slot_of_id_.end()) return false;
  DescriptorOf(it->second, descriptor);
  return true;
}

std::vector<ReferenceId> InvertedWordStore::Ids() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  std::vector<ReferenceId> ids;
  ids.reserve(slot_of_id_.size());
  for (const auto& entry : slot_of_id_) ids.push_back(entry.first);
  std::sort(ids.begin(), ids.end());
  return ids;
}

ReferenceId InvertedWordStore::next_id() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  return next_id_;
}

ReferenceId InvertedWordStore::VisitAll(const Visitor& visit) const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  // Slot order is id order unless entries were restored out of order; sort to be canonical.
  std::vector<std::pair<ReferenceId, SlotIndex>> order(slot_of_id_.begin(), slot_of_id_.end());
  std::sort(order.begin(), order.end());
  VladDescriptor d;  // one buffer for every visit: no allocation per reference
  for (const auto& [id, slot] : order) {
    DescriptorOf(slot, &d);
    visit(slots_[slot].info, d);
  }
  return next_id_;
}

size_t InvertedWordStore::memory_bytes() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  return MemoryBytesLocked();
}

DatabaseMemory InvertedWordStore::Memory() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  DatabaseMemory m;
  for (const WordBlock& block : blocks_) m.value_bytes += block.rows() * block.row_bytes();
  m.signature_bytes = signature_bytes_;
  m.total_bytes = MemoryBytesLocked();
  return m;
}

size_t InvertedWordStore::MemoryBytesLocked() const {
  size_t bytes = sizeof(*this) + blocks_.capacity() * sizeof(WordBlock);
  for (const WordBlock& block : blocks_) bytes += block.memory_bytes();
  bytes += slots_.capacity() * sizeof(Slot) + slot_keys_.capacity() * sizeof(SlotKey);
  for (const Slot& slot : slots_)
    bytes += slot.words.capacity() * sizeof(WordId) + HeapBytes(slot.info.source) + HeapBytes(slot.info.metadata) +
             HeapBytes(slot.info.frame_id) + 2 * HeapBytes(slot.info.key) + slot.info.regions.boxes.capacity() +
             slot.info.regions.codes.capacity();
  // unordered maps: one node (key, value, next pointer, cached hash) per entry plus the bucket array.
  bytes += slot_of_id_.size() * (sizeof(ReferenceId) + sizeof(SlotIndex) + 2 * sizeof(void*)) +
           slot_of_id_.bucket_count() * sizeof(void*);
  bytes += ids_of_key_.size() * (sizeof(std::string) + sizeof(ReferenceId) + 2 * sizeof(void*)) +
           ids_of_key_.bucket_count() * sizeof(void*);
  return bytes;
}

size_t InvertedWordStore::dead_slots() const {
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  return dead_;
}

}  // namespace vpr
