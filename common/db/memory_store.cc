#include "db/memory_store.h"

#include "db/database_file.h"
#include "util/check.h"

namespace vpr {

MemoryStore::MemoryStore(ReferenceDatabase& database, std::string snapshot_path)
    : database_(database), snapshot_path_(std::move(snapshot_path)) {}

MemoryStore::MemoryStore(std::unique_ptr<ReferenceDatabase> database, std::string snapshot_path)
    : owned_(std::move(database)), database_(*owned_), snapshot_path_(std::move(snapshot_path)) {}

ReferenceId MemoryStore::Add(const ReferenceInfo& info, const VladDescriptor& descriptor) {
  std::lock_guard<std::mutex> lock(mutex_);
  return database_.Add(info, descriptor);
}

std::vector<ReferenceId> MemoryStore::AddAll(const std::vector<ReferenceInfo>& infos,
                                             const std::vector<VladDescriptor>& descriptors) {
  VPR_CHECK(infos.size() == descriptors.size(), "add: ", infos.size(), " infos for ", descriptors.size(),
            " descriptors");
  std::lock_guard<std::mutex> lock(mutex_);
  // All or nothing: every entry checked before any is added.
  for (const VladDescriptor& d : descriptors) {
    VPR_CHECK(d.V == database_.V() && d.K == database_.K(), "add: descriptor of shape V=", d.V, " K=", d.K,
              ", the database holds V=", database_.V(), " K=", database_.K());
    d.Validate();
  }
  std::vector<ReferenceId> ids;
  ids.reserve(infos.size());
  for (size_t i = 0; i < infos.size(); ++i) ids.push_back(database_.Add(infos[i], descriptors[i]));
  return ids;
}

bool MemoryStore::Remove(ReferenceId id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return database_.Remove(id);
}

size_t MemoryStore::RemoveSource(const std::string& source) {
  std::lock_guard<std::mutex> lock(mutex_);
  return database_.RemoveSource(source);
}

void MemoryStore::Save() {
  VPR_CHECK(!snapshot_path_.empty(), "in-memory database: no snapshot file to save to");
  std::lock_guard<std::mutex> lock(mutex_);
  WriteDatabase(snapshot_path_, database_);
}

}  // namespace vpr
