// A ReferenceStore over a database in memory, saved only when asked (Save writes a snapshot): what a
// matcher without --database and the tests use. Changes are not journalled; a crash loses them.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "db/reference_store.h"

namespace vpr {

// Thread-safety: changes and Save are serialised by one mutex (AddAll is all or nothing, a snapshot
// sees no change half-done); searches on database() go on alongside.
class MemoryStore : public ReferenceStore {
 public:
  // `database` must outlive the store. `snapshot_path` empty: Save is refused.
  MemoryStore(ReferenceDatabase& database, std::string snapshot_path);
  // The store owns the database.
  explicit MemoryStore(std::unique_ptr<ReferenceDatabase> database, std::string snapshot_path = "");

  const ReferenceDatabase& database() const override { return database_; }
  ReferenceId Add(const ReferenceInfo& info, const VladDescriptor& descriptor) override;
  std::vector<ReferenceId> AddAll(const std::vector<ReferenceInfo>& infos,
                                  const std::vector<VladDescriptor>& descriptors) override;
  bool Remove(ReferenceId id) override;
  size_t RemoveSource(const std::string& source) override;
  void Save() override;
  std::string snapshot_path() const override { return snapshot_path_; }

 private:
  std::unique_ptr<ReferenceDatabase> owned_;
  ReferenceDatabase& database_;
  const std::string snapshot_path_;
  std::mutex mutex_;
};

}  // namespace vpr
