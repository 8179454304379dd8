#include "database_writer.h"

#include "db/database_file.h"
#include "util/check.h"

namespace vpr::matcher {

DatabaseWriter::DatabaseWriter(ReferenceDatabase& database, std::string snapshot_path)
    : database_(database), snapshot_path_(std::move(snapshot_path)) {}

ReferenceId DatabaseWriter::Apply(Mutation mutation) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A journal appends `mutation` here, before the database sees it.
  switch (mutation.kind) {
    case Mutation::Kind::kAdd:
      return database_.Add(mutation.info, mutation.descriptor);
  }
  Fail("unknown database mutation kind ", static_cast<int>(mutation.kind));
}

void DatabaseWriter::Save() {
  VPR_CHECK(!snapshot_path_.empty(), "this matcher has no database file to save to (start it with --database FILE)");
  std::lock_guard<std::mutex> lock(mutex_);
  WriteDatabase(snapshot_path_, database_);
}

}  // namespace vpr::matcher
