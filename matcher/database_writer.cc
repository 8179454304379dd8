#include "database_writer.h"

#include "util/check.h"

namespace vpr::matcher {

DatabaseWriter::DatabaseWriter(ReferenceStore& store) : store_(store) {}

DatabaseWriter::DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path)
    : owned_(std::make_unique<MemoryStore>(database, std::move(snapshot_path))), store_(*owned_) {}

Applied DatabaseWriter::Apply(Mutation mutation) {
  Applied done;
  switch (mutation.kind) {
    case Mutation::Kind::kAdd:
      done.id = store_.Add(mutation.info, mutation.descriptor);
      return done;
    case Mutation::Kind::kRemove:
      done.removed = store_.Remove(mutation.info.id) ? 1 : 0;
      return done;
    case Mutation::Kind::kRemoveSource:
      done.removed = store_.RemoveSource(mutation.info.source);
      return done;
  }
  Fail("unknown database mutation kind ", static_cast<int>(mutation.kind));
}

std::vector<ReferenceId> DatabaseWriter::AddAll(const std::vector<ReferenceInfo>& infos,
                                                const std::vector<VladDescriptor>& descriptors) {
  return store_.AddAll(infos, descriptors);
}

void DatabaseWriter::Save() {
  VPR_CHECK(!store_.snapshot_path().empty(),
            "this matcher has no database file to save to (start it with --database FILE)");
  store_.Save();
}

}  // namespace vpr::matcher
