#include "database_writer.h"

#include "db/database_file.h"
#include "util/check.h"

namespace vpr::matcher {

DatabaseWriter::DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path)
    : database_(&database), snapshot_path_(std::move(snapshot_path)) {}

DatabaseWriter::DatabaseWriter(DurableDatabase& durable) : durable_(&durable), snapshot_path_(durable.snapshot_path()) {}

ReferenceId DatabaseWriter::Apply(Mutation mutation) {
  switch (mutation.kind) {
    case Mutation::Kind::kAdd:
      if (durable_) return durable_->Add(mutation.info, mutation.descriptor);  // journalled first
      {
        std::lock_guard<std::mutex> lock(mutex_);
        return database_->Add(mutation.info, mutation.descriptor);
      }
  }
  Fail("unknown database mutation kind ", static_cast<int>(mutation.kind));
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
