// The reference database: the places a matcher knows, searched by VLAD dot product (FAISS `Index`
// style: one small interface, implementations behind it, I/O separate in db/database_file.h).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "db/source_scores.h"
#include "rerank/region_signature.h"
#include "vlad/vlad_descriptor.h"

namespace vpr {

// ReferenceId (the id users see): db/source_scores.h.

// Longest strings a database accepts (so every snapshot it writes can be read back).
constexpr size_t kMaxSourceLength = 4096;
constexpr size_t kMaxFrameIdLength = 4096;
constexpr size_t kMaxKeyLength = kMaxSourceLength + 32;  // room for the default key of the longest source
constexpr size_t kMaxMetadataLength = 1 << 20;

// What is known of a reference besides its descriptor.
struct ReferenceInfo {
  ReferenceId id = 0;     // assigned by the database on Add (from 1; 0 names no reference), never reused
  std::string source;     // robot / camera that enrolled it
  int64_t frame = 0;      // frame sequence within the source
  int64_t stamp_ns = 0;   // capture time, ns since the epoch
  std::string frame_id;   // the image's ROS frame_id (camera frame), or its file name for folders
  // Idempotency key: an enrolment whose key is already stored is a repeat (a retry), not a new place.
  // Empty on Add = DefaultReferenceKey(source, frame); the database stores the effective key.
  std::string key;
  std::string metadata;   // free form, carried through (e.g. a pose)
  RegionSignature regions;  // for spatial re-ranking; empty when the sender kept none
};

// "source\nframe" (decimal frame): the key of an enrolment that names none.
std::string DefaultReferenceKey(const std::string& source, int64_t frame);
// info.key, or the default key when it is empty.
std::string EffectiveKey(const ReferenceInfo& info);
// Throws vpr::Error starting with `who` ("reference database", "durable database") when a string is
// over its limit or the region signature is malformed.
void CheckReferenceInfo(const ReferenceInfo& info, const std::string& who);

struct Match {
  ReferenceId id = 0;
  float score = 0.f;
};

// Loop closure: a robot that enrols its frames and queries with the frame it has just seen must not
// be told it is where it just was. The references of `source` that are among its last `last_frames`
// frames, or younger than `age_ns`, counted back from the query's own frame and stamp, are left out;
// other sources are unaffected. Off unless last_frames or age_ns is above 0.
struct RecentExclusion {
  std::string source;       // the querying robot / camera
  int64_t frame = 0;        // the query's frame number within `source`
  int64_t stamp_ns = 0;     // the query's capture time
  int64_t last_frames = 0;  // > 0: leave out the source's references with frame > frame - last_frames
  int64_t age_ns = 0;       // > 0: leave out those with stamp_ns > stamp_ns - age_ns
  bool active() const { return last_frames > 0 || age_ns > 0; }
  // Whether a reference of `source` with this frame and stamp is left out (requires active()).
  bool Excludes(int64_t reference_frame, int64_t reference_stamp_ns) const;
};

// Per-query parameters (FAISS SearchParameters / IDSelector style).
struct SearchParams {
  int k = 10;                                // matches returned, best first (ties: lower id first)
  std::vector<std::string> include_sources;  // if non-empty, only these sources
  std::vector<std::string> exclude_sources;  // never these sources
  RecentExclusion recent;                    // and not the querying source's own recent frames
  void Check() const;
};

// The memory a database holds for its references (ReferenceDatabase::Memory).
struct DatabaseMemory {
  // Descriptor values: rows x K x 4 bytes (2 in half precision), the rows of removed references that
  // wait for compaction included.
  uint64_t value_bytes = 0;
  uint64_t signature_bytes = 0;  // region signatures (boxes + codes) of the references held
  // Everything allocated for the references (capacity, strings, indexes), both of the above included.
  uint64_t total_bytes = 0;
};

// Thread-safety: every implementation allows concurrent Search calls with each other and with
// Add/Remove (readers-writer lock inside).
class ReferenceDatabase {
 public:
  virtual ~ReferenceDatabase() = default;

  // Vocabulary every descriptor must come from, and its shape.
  virtual const std::string& vocabulary_id() const = 0;
  virtual int V() const = 0;
  virtual int K() const = 0;

  // Validates the descriptor (shape, sorted in-range words, finite values) and the info
  // (CheckReferenceInfo) and throws vpr::Error naming the problem, leaving the database unchanged;
  // otherwise stores it and returns its new id (info.id is ignored; an empty info.key is stored as
  // the default key). Duplicate keys are allowed here: refusing repeats is the caller's decision.
  virtual ReferenceId Add(const ReferenceInfo& info, const VladDescriptor& descriptor) = 0;
  // Top-k by score; throws (database unchanged) on a descriptor of another shape or invalid content.
  virtual std::vector<Match> Search(const VladDescriptor& query, const SearchParams& params) const = 0;
  // Search, and from the same scoring pass (the same floats) the score of every reference that
  // `params`' source filters and recent exclusion leave eligible, grouped by source and indexed by
  // frame into `all` (db/source_scores.h): what sequence matching needs (decision/query_decider.h).
  virtual std::vector<Match> SearchAndScoreAll(const VladDescriptor& query, const SearchParams& params,
                                               ScoresBySource* all) const = 0;
  // false when no such id.
  virtual bool Remove(ReferenceId id) = 0;
  // Number removed.
  virtual size_t RemoveSource(const std::string& source) = 0;

  virtual size_t size() const = 0;
  // Walks every reference's bookkeeping for total_bytes (about what one search costs, under the
  // same read lock).
  virtual DatabaseMemory Memory() const = 0;
  // Info of a reference (its region signature included); false when absent.
  virtual bool GetInfo(ReferenceId id, ReferenceInfo* info) const = 0;
  // The live reference stored under idempotency key `key` (the lowest id when duplicates were
  // allowed); 0 when none.
  virtual ReferenceId FindKey(const std::string& key) const = 0;
  // Descriptor of a reference (for snapshots and tests); false when absent.
  virtual bool GetDescriptor(ReferenceId id, VladDescriptor* descriptor) const = 0;
  // All ids in ascending order.
  virtual std::vector<ReferenceId> Ids() const = 0;
  // The id the next Add will assign (persisted so ids are never reused after a restart).
  virtual ReferenceId next_id() const = 0;
  // Restores an entry with a given id (loading a snapshot or replaying a journal); throws on a
  // duplicate id or id 0. Advances next_id past it.
  virtual void Restore(const ReferenceInfo& info, const VladDescriptor& descriptor) = 0;
  // Raises next_id to at least `id`, never lowers it (a snapshot whose newest references were
  // removed still must not hand their ids out again).
  virtual void RaiseNextId(ReferenceId id) = 0;

  using Visitor = std::function<void(const ReferenceInfo& info, const VladDescriptor& descriptor)>;
  // Calls `visit` for every reference in ascending id order under one read lock, so the sequence is
  // one point-in-time view (snapshots); returns next_id at that same point. `visit` must not call
  // back into the database.
  virtual ReferenceId VisitAll(const Visitor& visit) const = 0;
};

struct DatabaseOptions {
  std::string vocabulary_id;  // required
  int V = 0;                  // required
  int K = 0;                  // required
  int threads = 0;            // threads one search may use; 0 = all cores
  // Store rows as IEEE binary16 (half the memory and the bytes a query reads; queries stay float and
  // scores change by the rows' rounding only, see docs/scoring.md). GetDescriptor returns the rounded
  // values; snapshots hold them as float32 and do not record the flag (docs/formats.md).
  bool half_precision = false;
  void Check() const;
};

std::unique_ptr<ReferenceDatabase> CreateDatabase(const DatabaseOptions& options);

}  // namespace vpr
