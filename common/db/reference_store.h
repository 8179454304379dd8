// The one interface through which a reference database is changed and saved, whether it lives in
// memory only (db/memory_store.h) or survives crashes (db/durable_database.h): a service holds a
// ReferenceStore and never asks which.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/reference_database.h"

namespace vpr {

// Thread-safety: every implementation allows all of these from any threads at once, with searches on
// database() alongside.
class ReferenceStore {
 public:
  virtual ~ReferenceStore() = default;

  // For searches and reads; change it only through this interface.
  virtual const ReferenceDatabase& database() const = 0;

  // As ReferenceDatabase::Add; throws vpr::Error (nothing changed) on an invalid descriptor or info.
  virtual ReferenceId Add(const ReferenceInfo& info, const VladDescriptor& descriptor) = 0;
  // Several at once, with consecutive ids in the given order (returned). All or nothing: throws
  // vpr::Error naming the first invalid entry before anything is added.
  virtual std::vector<ReferenceId> AddAll(const std::vector<ReferenceInfo>& infos,
                                          const std::vector<VladDescriptor>& descriptors) = 0;
  // false when no such id.
  virtual bool Remove(ReferenceId id) = 0;
  // Number removed.
  virtual size_t RemoveSource(const std::string& source) = 0;

  // Writes the snapshot (temp file + fsync + rename); throws vpr::Error naming the file on failure,
  // the previous snapshot left in place. Refused when the store has no snapshot file.
  virtual void Save() = 0;
  // Where Save writes; empty when nowhere.
  virtual std::string snapshot_path() const = 0;
  // Bytes of the journal now, header included; 0 for a store without one (in memory).
  virtual uint64_t journal_bytes() const { return 0; }
  // Records in the journal now (since the last checkpoint); 0 for a store without one.
  virtual uint64_t journal_records() const { return 0; }
};

}  // namespace vpr
