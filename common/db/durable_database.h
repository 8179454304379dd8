// A reference database that survives crashes: a snapshot (db/database_file.h) plus a write-ahead
// journal (db/journal.h) in one folder. Every change is journalled and on disk before it is applied
// and acknowledged; opening loads the snapshot and replays the journal; a checkpoint writes a new
// snapshot and starts an empty journal. Formats and crash ordering: docs/formats.md, "Enrolment
// journal".
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "db/database_lock.h"
#include "db/journal.h"
#include "db/journal_replay.h"
#include "db/reference_database.h"
#include "db/reference_store.h"
#include "db/writer_priority_mutex.h"
#include "io/atomic_file.h"

namespace vpr {

// The points of Checkpoint() between which a crash leaves a distinct state on disk (test seam).
enum class CheckpointStep {
  kJournalRotated,          // journal renamed to <journal>.prev, a new empty one in place; old snapshot
  kSnapshotWritten,         // new snapshot renamed into place and the folder synced; <journal>.prev still there
  kPreviousJournalRemoved,  // <journal>.prev deleted: the checkpoint is complete
  kJournalStarting,         // about to create a new journal (a checkpoint's, or the retry of one that failed)
};

// What started a checkpoint.
enum class CheckpointTrigger {
  kRequested,      // Checkpoint() or Save() called (a matcher's "save" command, its clean stop)
  kAutomatic,      // the journal reached checkpoint_every_records or _bytes (the background thread)
  kFormatUpgrade,  // opening a journal of an older format version
};
const char* ToString(CheckpointTrigger trigger);  // "requested", "automatic", "format_upgrade"

// One checkpoint, finished or failed (DurableDatabaseOptions::on_checkpoint).
struct CheckpointReport {
  CheckpointTrigger trigger = CheckpointTrigger::kRequested;
  bool ok = false;
  std::string error;          // why it failed (!ok)
  double seconds = 0;         // from its start (waiting for a checkpoint in progress excluded) to its end
  double held_seconds = 0;    // of which changes were held back (the view and the journal rotation)
  size_t references = 0;      // in the snapshot (ok)
  uint64_t snapshot_bytes = 0;  // its size (ok)
};

struct DurableDatabaseOptions {
  std::string directory;      // holds snapshot.vdb and journal.log; created if missing
  std::string snapshot_file;  // instead of <directory>/snapshot.vdb (e.g. a matcher's --database FILE)
  std::string journal_file;   // instead of <directory>/journal.log (e.g. FILE.journal)
  // Locked (flock) from before anything is read until the database is closed, so that no second
  // process opens it: instead of <directory>/lock, or <snapshot_file>.lock.
  std::string lock_file;
  // A journal damaged in the middle (valid records after the damage): copy it aside and keep every
  // intact record, instead of refusing to open (docs/formats.md, "Enrolment journal": reading, damage and salvage).
  bool salvage = false;
  DatabaseOptions database;  // vocabulary id, V, K (required) and search threads
  // Automatic checkpoint once the journal holds this many records (0: never by count) ...
  uint64_t checkpoint_every_records = 10000;
  // ... or this many bytes (0: never by size). A journal this long takes about as long to replay.
  uint64_t checkpoint_every_bytes = uint64_t{256} << 20;
  bool background_checkpoints = true;  // run automatic checkpoints on a thread of this object
  int max_syncs_in_flight = 4;         // overlapping journal fdatasyncs (1: one at a time)
  // Where recovery notes (damage cut off, stale journal) and background checkpoint failures go,
  // one line each; default: stderr.
  std::function<void(const std::string& line)> log;
  // Test seam: the journal writer's system calls (a full disk on demand).
  JournalSystemCalls journal_calls = JournalSystemCalls::Real();
  // Test seam: called after each step of Checkpoint (changes flow meanwhile in a rotating checkpoint,
  // are held back in a blocking one); may throw to stop it there.
  std::function<void(CheckpointStep step)> on_checkpoint_step;
  // Called at the end of every checkpoint, successful or not, on the thread that ran it (metrics);
  // must not throw.
  std::function<void(const CheckpointReport& report)> on_checkpoint;
  // Throws vpr::Error unless the files are named (a directory, or both files) and the rest is valid.
  void Check() const;
};

// What opening found and did.
struct RecoveryReport {
  bool snapshot_loaded = false;
  size_t snapshot_references = 0;
  bool journal_found = false;
  JournalReplay replay;               // over the snapshot (replay.stale: discarded, already in it)
  // A checkpoint interrupted after rotating the journal leaves <journal>.prev: replayed before the
  // journal (or discarded as stale when the new snapshot made it).
  bool previous_journal_found = false;
  JournalReplay previous;
  std::vector<std::string> messages;  // also sent to options.log
};

// Changes go through Add / Remove / RemoveSource, each returning once its record is durable and the
// change applied; searches go to database() directly. Changes reach memory in journal order, so
// what is served is what a replay rebuilds. Ids are never reused, across restarts and checkpoints.
//
// Thread-safety: every method may be called from any threads at once; concurrent changes share
// journal writes and syncs (group commit), searches run alongside. Checkpoint holds new changes back
// while it writes the snapshot (the ones in flight finish first); searches go on.
class DurableDatabase : public ReferenceStore {
 public:
  // Opens or creates the folder (files given directly need their folders to exist), locks the lock
  // file, loads the snapshot if there is one and replays the journal (cutting a torn tail; a damaged
  // tail is cut with a copy of its bytes kept; reported in recovery()). Throws vpr::Error naming the
  // file for a database another process holds (naming it), a snapshot or journal of another
  // vocabulary or shape, a corrupt snapshot or journal header, a journal that continues another
  // snapshot, and a journal damaged in the middle (unless options.salvage).
  explicit DurableDatabase(DurableDatabaseOptions options);
  // Stops the background checkpoints; takes no checkpoint (the journal already holds everything).
  ~DurableDatabase() override;
  DurableDatabase(const DurableDatabase&) = delete;
  DurableDatabase& operator=(const DurableDatabase&) = delete;

  // For searches and reads; change it only through this class.
  const ReferenceDatabase& database() const override { return *database_; }

  // As ReferenceDatabase::Add, durable on return. Throws vpr::Error (nothing journalled or changed)
  // on an invalid descriptor or info, and when the journal cannot be written.
  ReferenceId Add(const ReferenceInfo& info, const VladDescriptor& descriptor) override;
  // Several at once, with consecutive ids in the given order (the returned ids), durable on return:
  // one journal write and sync for all of them, which is what lets one stream of enrolments (the
  // matcher's dispatcher) go faster than one sync per enrolment. All or nothing: throws vpr::Error
  // naming the first invalid entry before anything is journalled.
  std::vector<ReferenceId> AddAll(const std::vector<ReferenceInfo>& infos,
                                  const std::vector<VladDescriptor>& descriptors) override;
  // false when no such id (nothing journalled).
  bool Remove(ReferenceId id) override;
  // Number removed.
  size_t RemoveSource(const std::string& source) override;
  // ReferenceStore's Save: a Checkpoint.
  void Save() override { Checkpoint(); }

  // Writes a new snapshot and drops the journal it makes obsolete (steps and crash safety:
  // docs/formats.md). Changes are held back only while the point-in-time view is taken in memory
  // and the journal is rotated (<journal> -> <journal>.prev, a new empty <journal>); they go on into
  // the new journal while the snapshot is written and synced, after which <journal>.prev is deleted.
  // When a previous checkpoint left <journal>.prev behind, this one holds changes back throughout
  // (its snapshot must cover both journals). Throws vpr::Error naming the file on failure; if no
  // journal could be started, changes are refused until a later Checkpoint succeeds. Reported to
  // options.on_checkpoint either way.
  void Checkpoint(CheckpointTrigger trigger = CheckpointTrigger::kRequested);
  // Whether the journal has reached the checkpoint policy's size.
  bool CheckpointDue() const;

  const RecoveryReport& recovery() const { return recovery_; }
  std::string snapshot_path() const override;
  std::string journal_path() const;
  std::string lock_path() const;
  std::string previous_journal_path() const { return journal_path() + ".prev"; }
  uint64_t journal_records() const override { return journal_records_.load(); }  // since the last checkpoint
  uint64_t journal_bytes() const override;                              // header included
  // The last background checkpoint failure ("" when the last one succeeded or none ran).
  std::string last_checkpoint_error() const;

 private:
  void Recover();
  void Log(const std::string& line);
  // Appends `records` (consecutive) and, once durable, runs `apply` in journal order; returns what
  // it returns. Caller holds gate_ shared.
  size_t Commit(std::vector<std::vector<uint8_t>> records, const std::function<size_t()>& apply);
  size_t Commit(std::vector<uint8_t> record, const std::function<size_t()>& apply);
  void CheckWritable() const;  // gate_ held
  // A checkpoint that failed to start the new journal left none: try again (takes gate_ exclusively).
  void RestartJournalIfMissing();
  // After a refused append (nothing of it in the journal): the ids it took are handed out again.
  void GiveBackRefusedIds();
  // Checkpoint's work (checkpoint_mutex_ held), filling `report`'s counts and held_seconds.
  void WriteCheckpoint(CheckpointReport* report);
  // The parts of Checkpoint (gate_ held exclusively by the caller where noted).
  void StartJournal(ReferenceId base_next_id);  // a new empty journal in place, writer open (gate_)
  void MarkJournalMissing(ReferenceId base_next_id);  // journal_ is null: changes retry StartJournal (gate_)
  void ResetCheckpointPolicy();                  // counters for a fresh journal (gate_)
  void BlockingCheckpoint(AtomicFileWriter& snapshot, ReferenceId next);  // gate_
  bool DueLocked() const;      // gate_ held
  void WakeCheckpointerIfDue();
  void CheckpointLoop();

  DurableDatabaseOptions options_;
  std::unique_ptr<DatabaseLock> lock_;  // held for the object's life, taken before anything is read
  std::unique_ptr<ReferenceDatabase> database_;
  RecoveryReport recovery_;

  // Shared by changes for their whole run, exclusive for a checkpoint (writer priority, so a stream
  // of enrolments cannot starve it).
  mutable WriterPriorityMutex gate_;
  std::unique_ptr<JournalWriter> journal_;  // null after a checkpoint failed half-way
  std::string refusal_;                     // why changes are refused while journal_ is null
  std::atomic<bool> journal_missing_{false};  // journal_ is null: a change first retries StartJournal
  ReferenceId restart_base_ = 1;              // ... with this base next id (gate_)
  std::string restart_refusal_;               // ... and refuses with this while it fails (gate_)
  std::atomic<ReferenceId> next_id_{1};     // the id the next Add takes
  std::atomic<uint64_t> journal_records_{0};
  // Journal records / bytes at which a checkpoint is due (0: never); moved on after a failed one.
  std::atomic<uint64_t> due_records_{0}, due_bytes_{0};
  // <journal>.prev is on disk (a checkpoint was interrupted before deleting it): the next checkpoint
  // covers both journals, holding changes back throughout. Changed only by Checkpoint and Recover.
  std::atomic<bool> previous_pending_{false};

  // Changes reach memory in their journal order: sequence n waits for n - 1, on condition variable
  // n % kTurns, so finishing one wakes only the next (waking every waiter at every step costs a
  // context switch per waiter per change; sharing a slot only costs a spurious wake-up).
  static constexpr size_t kTurns = 64;
  std::mutex apply_mutex_;
  std::condition_variable turns_[kTurns];
  uint64_t applied_ = 0;

  std::mutex checkpoint_mutex_;  // one checkpoint at a time
  mutable std::mutex background_mutex_;
  std::condition_variable background_wake_;
  bool background_requested_ = false;
  bool stopping_ = false;
  std::string last_checkpoint_error_;
  std::thread checkpointer_;
};

}  // namespace vpr
