// The in-memory ReferenceStore (common/db/memory_store.h): changes go to the database it wraps,
// AddAll is all or nothing, Save writes a snapshot that reads back, and is refused without a file.
#include "db/memory_store.h"

#include <gtest/gtest.h>

#include "db/database_file.h"
#include "db/durable_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::DescriptorOf;
using testing::SeededInfo;
using testing::TempDir;

std::unique_ptr<ReferenceDatabase> Empty() {
  DatabaseOptions o;
  o.vocabulary_id = "vocab-m1";
  o.V = testing::kDurableV;
  o.K = testing::kDurableK;
  o.threads = 1;
  return CreateDatabase(o);
}

TEST(MemoryStore, ChangesReachTheDatabaseAndSaveWritesIt) {
  TempDir dir;
  MemoryStore store(Empty(), dir.File("s.vdb"));
  ReferenceStore& s = store;  // used through the interface, as the matcher does
  EXPECT_EQ(s.Add(SeededInfo(1), DescriptorOf(1)), 1u);
  EXPECT_EQ(s.AddAll({SeededInfo(2), SeededInfo(3)}, {DescriptorOf(2), DescriptorOf(3)}), (std::vector<ReferenceId>{2, 3}));
  EXPECT_TRUE(s.Remove(2));
  EXPECT_FALSE(s.Remove(2));
  EXPECT_EQ(s.RemoveSource(SeededInfo(1).source), 1u);  // "robot-1": id 1 only (3 is robot-0)
  EXPECT_EQ(s.database().Ids(), std::vector<ReferenceId>{3});
  EXPECT_EQ(s.snapshot_path(), dir.File("s.vdb"));
  s.Save();
  const std::unique_ptr<ReferenceDatabase> back = ReadDatabase(dir.File("s.vdb"), "vocab-m1", 1);
  EXPECT_EQ(back->Ids(), std::vector<ReferenceId>{3});
  EXPECT_EQ(back->next_id(), 4u);
}

TEST(MemoryStore, AddAllIsAllOrNothingAndSaveNeedsAFile) {
  auto db = Empty();
  MemoryStore store(*db, "");
  VladDescriptor bad = DescriptorOf(5);
  bad.words = {3, 1};  // not ascending
  bad.values.resize(2 * testing::kDurableK);
  EXPECT_VPR_ERROR(store.AddAll({SeededInfo(4), SeededInfo(5)}, {DescriptorOf(4), bad}), "ascending");
  EXPECT_EQ(db->size(), 0u);
  EXPECT_EQ(db->next_id(), 1u);
  EXPECT_VPR_ERROR(store.Save(), "no snapshot file to save to");
}

}  // namespace
}  // namespace vpr
