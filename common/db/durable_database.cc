#include "db/durable_database.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "db/database_file.h"
#include "db/file_vocabulary.h"
#include "io/byte_io.h"
#include "util/check.h"

namespace vpr {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSnapshotName = "snapshot.vdb";
constexpr const char* kJournalName = "journal.log";
constexpr const char* kLockName = "lock";

// What InvertedWordStore::Add would refuse, checked before the record is journalled so that the
// journal only ever holds changes that apply.
void CheckAddable(const ReferenceInfo& info, const VladDescriptor& d, const ReferenceDatabase& db) {
  VPR_CHECK(d.V == db.V() && d.K == db.K(), "durable database (vocabulary '", db.vocabulary_id(),
            "'): add: descriptor of shape V=", d.V, " K=", d.K, ", the database holds V=", db.V(), " K=", db.K(),
            " (encoded with another vocabulary or network layer?)");
  try {
    d.Validate();
  } catch (const Error& e) {
    Fail("durable database: add: invalid descriptor: ", e.what());
  }
  CheckReferenceInfo(info, "durable database");
}

std::string ParentOf(const std::string& file) {
  const fs::path parent = fs::path(file).parent_path();
  return parent.empty() ? "." : parent.string();
}

void RemoveLeftover(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);  // a .tmp never renamed into place is no part of the state
}

}  // namespace

void DurableDatabaseOptions::Check() const {
  VPR_CHECK(!directory.empty() || (!snapshot_file.empty() && !journal_file.empty()),
            "durable database: a folder is required (or both a snapshot file and a journal file)");
  database.Check();
  VPR_CHECK(max_syncs_in_flight >= 1 && max_syncs_in_flight <= 64,
            "durable database: max_syncs_in_flight must be in [1, 64], got ", max_syncs_in_flight);
}

DurableDatabase::DurableDatabase(DurableDatabaseOptions options) : options_(std::move(options)) {
  options_.Check();
  if (!options_.log) options_.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  Recover();
  // Records are only ever appended in the current layout: a journal of an older format version is
  // folded into a new snapshot (and a fresh journal) before any change.
  if (recovery_.journal_found && !recovery_.replay.stale && recovery_.replay.header.version < kJournalVersion) {
    Log("journal '" + journal_path() + "' is format version " + std::to_string(recovery_.replay.header.version) +
        ": converting it to version " + std::to_string(kJournalVersion) + " with a checkpoint");
    Checkpoint(CheckpointTrigger::kFormatUpgrade);
  }
  due_records_ = options_.checkpoint_every_records;
  due_bytes_ = options_.checkpoint_every_bytes;
  if (options_.background_checkpoints) checkpointer_ = std::thread(&DurableDatabase::CheckpointLoop, this);
  WakeCheckpointerIfDue();  // a long journal replayed at open is folded into a snapshot soon
}

DurableDatabase::~DurableDatabase() {
  {
    std::lock_guard<std::mutex> lock(background_mutex_);
    stopping_ = true;
  }
  background_wake_.notify_all();
  if (checkpointer_.joinable()) checkpointer_.join();
}

std::string DurableDatabase::snapshot_path() const {
  return options_.snapshot_file.empty() ? (fs::path(options_.directory) / kSnapshotName).string()
                                        : options_.snapshot_file;
}
std::string DurableDatabase::journal_path() const {
  return options_.journal_file.empty() ? (fs::path(options_.directory) / kJournalName).string() : options_.journal_file;
}
std::string DurableDatabase::lock_path() const {
  if (!options_.lock_file.empty()) return options_.lock_file;
  return options_.directory.empty() ? options_.snapshot_file + ".lock"
                                    : (fs::path(options_.directory) / kLockName).string();
}

void DurableDatabase::Log(const std::string& line) { options_.log("vpr durable database: " + line); }

void DurableDatabase::Recover() {
  const DatabaseOptions& o = options_.database;
  if (!options_.directory.empty()) {
    std::error_code ec;
    fs::create_directories(options_.directory, ec);
    VPR_CHECK(fs::is_directory(options_.directory), "durable database: cannot create folder '", options_.directory,
              "': ", ec ? ec.message() : "a file of that name is in the way");
  }
  const std::string snapshot = snapshot_path(), journal = journal_path();
  for (const std::string& file : {snapshot, journal, lock_path()}) {
    VPR_CHECK(fs::is_directory(ParentOf(file)), "durable database: folder '", ParentOf(file), "' of '", file,
              "' does not exist");
  }
  // Before anything is read or written: a second process on the same files would interleave its
  // journal records with this one's.
  lock_ = std::make_unique<DatabaseLock>(lock_path(), "database '" + snapshot + "'");
  RemoveLeftover(snapshot + ".tmp");
  RemoveLeftover(journal + ".tmp");

  if (fs::exists(snapshot)) {
    // The header first: a snapshot of another vocabulary or shape is named as such before it is loaded.
    const SnapshotHeader header = ReadSnapshotHeader(snapshot);
    CheckFileVocabulary("snapshot '" + snapshot + "'", header.vocabulary_id, header.V, header.K, o.vocabulary_id,
                        o.V, o.K);
    database_ = ReadDatabase(snapshot, o.vocabulary_id, o.threads, o.half_precision);
    recovery_.snapshot_loaded = true;
    recovery_.snapshot_references = database_->size();
  } else {
    database_ = CreateDatabase(o);
  }
  // A checkpoint interrupted between rotating the journal and deleting <journal>.prev: the older
  // journal goes first. Stale (its records are in the snapshot the checkpoint wrote) it is deleted;
  // otherwise the snapshot is the older one, and the next checkpoint will cover both journals.
  const std::string previous = previous_journal_path();
  recovery_.previous_journal_found = fs::exists(previous);
  bool previous_replayed = false;
  JournalReplayOptions replay_options;
  replay_options.salvage = options_.salvage;
  if (recovery_.previous_journal_found) {
    recovery_.previous = ReplayJournal(previous, *database_, replay_options);
    const JournalReplay& p = recovery_.previous;
    recovery_.messages.insert(recovery_.messages.end(), p.messages.begin(), p.messages.end());
    if (p.stale) {
      recovery_.messages.push_back("previous journal '" + previous + "' is already in snapshot '" + snapshot +
                                   "' (a checkpoint was interrupted after writing it); removed");
      fs::remove(previous);
      SyncDirectory(ParentOf(previous));
    } else {
      recovery_.messages.push_back("replayed " + std::to_string(p.records) + " records of previous journal '" +
                                   previous + "' (a checkpoint was interrupted before its snapshot was written)");
      previous_replayed = true;
      previous_pending_ = true;
    }
  }
  recovery_.journal_found = fs::exists(journal);
  if (recovery_.journal_found) {
    // Started at the rotation, the journal continues every id of the previous one (ids spent by
    // failed appends included).
    if (previous_replayed) database_->RaiseNextId(JournalReader(journal).header().base_next_id);
    recovery_.replay = ReplayJournal(journal, *database_, replay_options);
    const JournalReplay& r = recovery_.replay;
    recovery_.messages.insert(recovery_.messages.end(), r.messages.begin(), r.messages.end());
    if (r.stale) {
      recovery_.messages.push_back(
          "journal '" + journal + "' continues next id " + std::to_string(r.header.base_next_id) + " but snapshot '" +
          snapshot + "' is newer (next id " + std::to_string(database_->next_id()) +
          "): a checkpoint was interrupted after writing the snapshot, which holds every change of the journal; "
          "starting a new journal");
    }
  }
  if (!recovery_.journal_found || recovery_.replay.stale) {
    CreateJournalFile(journal, JournalHeader{o.vocabulary_id, o.V, o.K, database_->next_id()});
  } else {
    journal_records_ = recovery_.replay.records;
  }
  for (const std::string& m : recovery_.messages) Log(m);
  next_id_ = database_->next_id();
  journal_ = std::make_unique<JournalWriter>(journal, options_.max_syncs_in_flight, options_.journal_calls);
}

void DurableDatabase::CheckWritable() const {
  VPR_CHECK(journal_ != nullptr, refusal_);
}

void DurableDatabase::RestartJournalIfMissing() {
  if (!journal_missing_) return;
  std::unique_lock<WriterPriorityMutex> hold(gate_);
  if (journal_) return;
  // The checkpoint that could not start it (a full disk) left everything else consistent: the journal
  // it would have started is started now, once there is space.
  const std::string refusal = restart_refusal_;
  try {
    StartJournal(restart_base_);
    refusal_.clear();
    ResetCheckpointPolicy();  // the new writer numbers its records from 1
    Log("started journal '" + journal_path() + "' that a failed checkpoint could not: changes are accepted again");
  } catch (const Error& e) {
    restart_refusal_ = refusal;
    refusal_ = refusal + " (starting it again failed: " + e.what() + ")";
  }
}

void DurableDatabase::GiveBackRefusedIds() {
  // Exclusive: no change in flight, so memory holds every change the journal does. Ids above the
  // last one stored are free again, unless a failure left records in doubt in the file.
  std::unique_lock<WriterPriorityMutex> hold(gate_);
  if (journal_ && !journal_->poisoned()) next_id_ = database_->next_id();
}

size_t DurableDatabase::Commit(std::vector<uint8_t> record, const std::function<size_t()>& apply) {
  std::vector<std::vector<uint8_t>> one;
  one.push_back(std::move(record));
  return Commit(std::move(one), apply);
}

size_t DurableDatabase::Commit(std::vector<std::vector<uint8_t>> records, const std::function<size_t()>& apply) {
  const uint64_t n = records.size();
  const uint64_t seq = journal_->AppendAll(std::move(records));  // the last of [seq - n + 1, seq]
  journal_records_ += n;
  std::unique_lock<std::mutex> lock(apply_mutex_);
  turns_[(seq - n + 1) % kTurns].wait(lock, [&] { return applied_ + n == seq; });
  lock.unlock();
  // Only this thread may apply now: sequence seq + 1 waits for it, even if apply throws.
  struct Done {
    DurableDatabase* self;
    uint64_t seq;
    ~Done() {
      {
        std::lock_guard<std::mutex> l(self->apply_mutex_);
        self->applied_ = seq;
      }
      self->turns_[(seq + 1) % kTurns].notify_all();
    }
  } done{this, seq};
  return apply();
}

ReferenceId DurableDatabase::Add(const ReferenceInfo& info, const VladDescriptor& descriptor) {
  CheckAddable(info, descriptor, *database_);
  RestartJournalIfMissing();
  ReferenceId id = 0;
  try {
    std::shared_lock<WriterPriorityMutex> hold(gate_);
    CheckWritable();
    // Taken under the gate, so every ADD of a journal has an id at or above its base next id.
    id = next_id_++;
    ReferenceInfo with_id = info;
    with_id.id = id;
    with_id.key = EffectiveKey(info);  // journalled as stored, so a replay needs no rule
    Commit(EncodeJournalAdd(with_id, descriptor), [&] {
      database_->Restore(with_id, descriptor);
      return size_t{1};
    });
  } catch (const JournalRefused&) {
    GiveBackRefusedIds();  // nothing of it is in the journal: its id is not spent
    throw;
  }
  WakeCheckpointerIfDue();
  return id;
}

std::vector<ReferenceId> DurableDatabase::AddAll(const std::vector<ReferenceInfo>& infos,
                                                 const std::vector<VladDescriptor>& descriptors) {
  VPR_CHECK(infos.size() == descriptors.size(), "durable database: add: ", infos.size(), " infos for ",
            descriptors.size(), " descriptors");
  for (size_t i = 0; i < infos.size(); ++i) {
    try {
      CheckAddable(infos[i], descriptors[i], *database_);
    } catch (const Error& e) {
      Fail("entry ", i, " of ", infos.size(), ": ", e.what());
    }
  }
  std::vector<ReferenceId> ids;
  if (infos.empty()) return ids;
  RestartJournalIfMissing();
  try {
    std::shared_lock<WriterPriorityMutex> hold(gate_);
    CheckWritable();
    const ReferenceId first = next_id_.fetch_add(infos.size());
    std::vector<ReferenceInfo> with_ids = infos;
    std::vector<std::vector<uint8_t>> records;
    records.reserve(infos.size());
    for (size_t i = 0; i < infos.size(); ++i) {
      with_ids[i].id = first + i;
      with_ids[i].key = EffectiveKey(infos[i]);
      ids.push_back(first + i);
      records.push_back(EncodeJournalAdd(with_ids[i], descriptors[i]));
    }
    Commit(std::move(records), [&] {
      for (size_t i = 0; i < with_ids.size(); ++i) database_->Restore(with_ids[i], descriptors[i]);
      return with_ids.size();
    });
  } catch (const JournalRefused&) {
    GiveBackRefusedIds();
    throw;
  }
  WakeCheckpointerIfDue();
  return ids;
}

bool DurableDatabase::Remove(ReferenceId id) {
  RestartJournalIfMissing();
  size_t removed = 0;
  {
    std::shared_lock<WriterPriorityMutex> hold(gate_);
    CheckWritable();
    // An id not present now is not worth a sync: only a guessed id can be in flight, and its ADD
    // then applies after this no-op, in memory as in a replay.
    ReferenceInfo present;
    if (!database_->GetInfo(id, &present)) return false;
    removed = Commit(EncodeJournalRemove(id), [&] { return database_->Remove(id) ? size_t{1} : size_t{0}; });
  }
  WakeCheckpointerIfDue();
  return removed == 1;
}

size_t DurableDatabase::RemoveSource(const std::string& source) {
  VPR_CHECK(source.size() <= kMaxSourceLength, "durable database: source name of ", source.size(),
            " bytes exceeds the limit of ", kMaxSourceLength);
  RestartJournalIfMissing();
  size_t removed = 0;
  {
    std::shared_lock<WriterPriorityMutex> hold(gate_);
    CheckWritable();
    removed = Commit(EncodeJournalRemoveSource(source), [&] { return database_->RemoveSource(source); });
  }
  WakeCheckpointerIfDue();
  return removed;
}

void DurableDatabase::MarkJournalMissing(ReferenceId base_next_id) {
  restart_base_ = base_next_id;
  restart_refusal_ = refusal_;
  journal_missing_ = true;
}

void DurableDatabase::StartJournal(ReferenceId base_next_id) {
  const DatabaseOptions& o = options_.database;
  // Until it is in place, a change retries it (RestartJournalIfMissing) with the refusal to give.
  MarkJournalMissing(base_next_id);
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kJournalStarting);
  CreateJournalFile(journal_path(), JournalHeader{o.vocabulary_id, o.V, o.K, base_next_id});
  journal_ = std::make_unique<JournalWriter>(journal_path(), options_.max_syncs_in_flight, options_.journal_calls);
  journal_missing_ = false;
}

void DurableDatabase::ResetCheckpointPolicy() {
  applied_ = 0;  // the new writer numbers its records from 1
  journal_records_ = 0;
  due_records_ = options_.checkpoint_every_records;
  due_bytes_ = options_.checkpoint_every_bytes;
}

const char* ToString(CheckpointTrigger trigger) {
  switch (trigger) {
    case CheckpointTrigger::kRequested: return "requested";
    case CheckpointTrigger::kAutomatic: return "automatic";
    case CheckpointTrigger::kFormatUpgrade: return "format_upgrade";
  }
  return "requested";
}

void DurableDatabase::Checkpoint(CheckpointTrigger trigger) {
  std::lock_guard<std::mutex> one(checkpoint_mutex_);
  CheckpointReport report;
  report.trigger = trigger;
  const auto start = std::chrono::steady_clock::now();
  auto finish = [&] {
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options_.on_checkpoint) options_.on_checkpoint(report);
  };
  try {
    WriteCheckpoint(&report);
  } catch (const std::exception& e) {
    report.error = e.what();
    finish();
    throw;
  }
  report.ok = true;
  finish();
}

void DurableDatabase::WriteCheckpoint(CheckpointReport* report) {
  const std::string journal = journal_path(), previous = previous_journal_path();
  std::unique_ptr<AtomicFileWriter> snapshot;
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto ms_since = [&](std::chrono::steady_clock::time_point t) {
    return std::to_string(static_cast<long long>(seconds_since(t) * 1000));
  };
  std::string held;
  size_t references = 0;
  {
    std::unique_lock<WriterPriorityMutex> hold(gate_);
    // No change is in flight: memory is the snapshot plus every record of the journal(s), applied.
    database_->RaiseNextId(next_id_);  // ids taken by changes whose append failed stay spent
    const ReferenceId next = database_->next_id();
    // The view: streamed to <snapshot>.tmp through the page cache; the disk is waited for later.
    snapshot = std::make_unique<AtomicFileWriter>(snapshot_path());
    StreamDatabase(*database_, *snapshot);
    references = database_->size();
    report->references = references;
    if (previous_pending_ || !journal_) {
      BlockingCheckpoint(*snapshot, next);
      report->held_seconds = seconds_since(start);
      report->snapshot_bytes = snapshot->size();
      Log("checkpoint: " + std::to_string(references) + " references (" + std::to_string(snapshot->size() >> 20) +
          " MiB) written to '" + snapshot_path() + "' in " + ms_since(start) +
          " ms, changes held back throughout (a journal.prev to cover)");
      return;
    }
    // Rotate: the journal becomes <journal>.prev (kept until the new snapshot is durable), and an
    // empty journal continuing `next` takes its place.
    journal_.reset();
    std::error_code ec;
    fs::rename(journal, previous, ec);
    if (ec) {
      // Nothing changed on disk: go on appending to the same journal (a new writer numbers from 1).
      journal_ = std::make_unique<JournalWriter>(journal, options_.max_syncs_in_flight, options_.journal_calls);
      applied_ = 0;
      Fail("durable database: cannot rename journal '", journal, "' to '", previous, "': ", ec.message());
    }
    previous_pending_ = true;
    refusal_ = "durable database '" + snapshot_path() + "': a checkpoint rotated journal '" + journal +
               "' but could not start a new one; changes are refused until it can be started (each change tries "
               "again) or a checkpoint succeeds";
    MarkJournalMissing(next);
    SyncDirectory(ParentOf(journal));
    StartJournal(next);
    refusal_.clear();
    ResetCheckpointPolicy();
    report->held_seconds = seconds_since(start);
    held = ms_since(start);
  }
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kJournalRotated);
  // Changes go on into the new journal meanwhile; until the rename the old snapshot stands, with
  // <journal>.prev and the new journal replayed over it.
  snapshot->Commit();
  SyncDirectory(ParentOf(snapshot_path()));
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kSnapshotWritten);
  std::error_code ec;
  fs::remove(previous, ec);
  VPR_CHECK(!ec, "durable database: cannot delete the previous journal '", previous, "': ", ec.message(),
            " (the next checkpoint tries again)");
  previous_pending_ = false;
  SyncDirectory(ParentOf(previous));
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kPreviousJournalRemoved);
  report->snapshot_bytes = snapshot->size();
  Log("checkpoint: " + std::to_string(references) + " references (" + std::to_string(snapshot->size() >> 20) +
      " MiB) written to '" + snapshot_path() + "' in " + ms_since(start) + " ms; changes held back for " + held +
      " ms (the view and the journal rotation)");
}

void DurableDatabase::BlockingCheckpoint(AtomicFileWriter& snapshot, ReferenceId next) {
  // Step 1: the snapshot, durable and in place. Until the rename the old snapshot + journal(s) stand.
  snapshot.Commit();
  SyncDirectory(ParentOf(snapshot_path()));
  // From here the journals are stale (the live one's base next id is below the snapshot's whenever
  // it holds an ADD): appending to it would put acknowledged changes where open discards them.
  journal_.reset();
  refusal_ = "durable database '" + snapshot_path() +
             "': a checkpoint wrote the snapshot but could not start a new journal; changes are refused until it "
             "can be started (each change tries again) or a checkpoint succeeds";
  MarkJournalMissing(next);
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kSnapshotWritten);
  std::error_code ec;
  fs::remove(previous_journal_path(), ec);
  if (!ec) previous_pending_ = false;
  // Step 2: the empty journal continuing this snapshot, durable and in place.
  StartJournal(next);
  refusal_.clear();
  ResetCheckpointPolicy();
  if (options_.on_checkpoint_step) options_.on_checkpoint_step(CheckpointStep::kPreviousJournalRemoved);
}

uint64_t DurableDatabase::journal_bytes() const {
  std::shared_lock<WriterPriorityMutex> hold(gate_);
  return journal_ ? journal_->size_bytes() : 0;
}

bool DurableDatabase::DueLocked() const {
  if (!journal_) return true;  // only a checkpoint lets changes in again
  const uint64_t records = due_records_.load(), bytes = due_bytes_.load();
  return (records > 0 && journal_records_.load() >= records) || (bytes > 0 && journal_->size_bytes() >= bytes);
}

bool DurableDatabase::CheckpointDue() const {
  std::shared_lock<WriterPriorityMutex> hold(gate_);
  return DueLocked();
}

std::string DurableDatabase::last_checkpoint_error() const {
  std::lock_guard<std::mutex> lock(background_mutex_);
  return last_checkpoint_error_;
}

void DurableDatabase::WakeCheckpointerIfDue() {
  if (!options_.background_checkpoints || !CheckpointDue()) return;
  {
    std::lock_guard<std::mutex> lock(background_mutex_);
    background_requested_ = true;
  }
  background_wake_.notify_one();
}

void DurableDatabase::CheckpointLoop() {
  std::unique_lock<std::mutex> lock(background_mutex_);
  for (;;) {
    background_wake_.wait(lock, [&] { return stopping_ || background_requested_; });
    if (stopping_) return;
    background_requested_ = false;
    lock.unlock();
    std::string error;
    try {
      if (CheckpointDue()) Checkpoint(CheckpointTrigger::kAutomatic);
    } catch (const std::exception& e) {
      error = e.what();
      // Try again only after as much journal again, not at every change (a full disk stays full).
      if (options_.checkpoint_every_records > 0) due_records_ = journal_records_ + options_.checkpoint_every_records;
      if (options_.checkpoint_every_bytes > 0) due_bytes_ = journal_bytes() + options_.checkpoint_every_bytes;
      Log("automatic checkpoint failed: " + error);
    }
    lock.lock();
    last_checkpoint_error_ = error;
  }
}

}  // namespace vpr
