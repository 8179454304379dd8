#include "database_writer.h"

#include "db/database_file.h"
#include "util/check.h"

namespace vpr::matcher {

DatabaseWriter::DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path)
    : database_(&database), snapshot_path_(std::move(snapshot_path)) {}

DatabaseWriter::DatabaseWriter(DurableDatabase& durable) : durable_(&durable), snapshot_path_(durable.snapshot_path()) {}

Applied DatabaseWriter::Apply(Mutation mutation) {
  Applied done;
  // Durable: journalled first (DurableDatabase orders and syncs itself).
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (!durable_) lock.lock();
  switch (mutation.kind) {
    case Mutation::Kind::kAdd:
      done.id = durable_ ? durable_->Add(mutation.info, mutation.descriptor)
                         : database_->Add(mutation.info, mutation.descriptor);
      return done;
    case Mutation::Kind::kRemove:
      done.removed = (durable_ ? durable_->Remove(mutation.info.id) : database_->Remove(mutation.info.id)) ? 1 : 0;
      return done;
    case Mutation::Kind::kRemoveSource:
      done.removed =
          durable_ ? durable_->RemoveSource(mutation.info.source) : database_->RemoveSource(mutation.info.source);
      return done;
  }
  Fail("unknown database mutation kind ", static_cast<int>(mutation.kind));
}

std::vector<ReferenceId> DatabaseWriter::AddAll(const std::vector<ReferenceInfo>& infos,
                                                const std::vector<VladDescriptor>& descriptors) {
  if (durable_) return durable_->AddAll(infos, descriptors);
  VPR_CHECK(infos.size() == descriptors.size(), "add: ", infos.size(), " infos for ", descriptors.size(),
            " descriptors");
  std::lock_guard<std::mutex> lock(mutex_);
  // All or nothing, as in durable mode: check every entry before adding any.
  for (const VladDescriptor& d : descriptors) {
    VPR_CHECK(d.V == database_->V() && d.K == database_->K(), "add: descriptor of shape V=", d.V, " K=", d.K,
              ", the database holds V=", database_->V(), " K=", database_->K());
    d.Validate();
  }
  std::vector<ReferenceId> ids;
  for (size_t i = 0; i < infos.size(); ++i) ids.push_back(database_->Add(infos[i], descriptors[i]));
  return ids;
}

void DatabaseWriter::Save() {
  VPR_CHECK(!snapshot_path_.empty(), "this matcher has no database file to save to (start it with --database FILE)");
  if (durable_) {
    durable_->Checkpoint();
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  WriteDatabase(snapshot_path_, *database_);
}

}  // namespace vpr::matcher
