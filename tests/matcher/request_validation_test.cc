#include "request_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "db/reference_database.h"

namespace vpr::matcher {
namespace {

const VocabularyIdentity kVocabulary{"0a1b2c3d", 8, 2};

// Words 1 and 4 of V=8, K=2.
vpr_msgs::msg::Descriptor Good(uint8_t kind = vpr_msgs::msg::KIND_ENROL) {
  vpr_msgs::msg::Descriptor m;
  m.client_id("host-1-abc");
  m.sequence_number(9);
  m.source("cam0");
  m.frame(12);
  m.vocabulary_id("0a1b2c3d");
  m.num_words(8);
  m.dim(2);
  m.kind(kind);
  m.words({1, 4});
  m.values({0.5f, -0.5f, 0.25f, 1.f});
  return m;
}

std::string Reason(const vpr_msgs::msg::Descriptor& m) { return ValidateDescriptor(m, kVocabulary).reason; }

TEST(RequestValidation, AcceptsWellFormedEnrolmentsQueriesAndMaps) {
  EXPECT_TRUE(ValidateDescriptor(Good(), kVocabulary).ok());
  EXPECT_TRUE(ValidateDescriptor(Good(vpr_msgs::msg::KIND_QUERY), kVocabulary).ok());
  EXPECT_TRUE(ValidateDescriptor(Good(vpr_msgs::msg::KIND_MAP), kVocabulary).ok());
  EXPECT_TRUE(Enrols(Good(vpr_msgs::msg::KIND_MAP)) && Searches(Good(vpr_msgs::msg::KIND_MAP)));
  EXPECT_TRUE(Enrols(Good()) && !Searches(Good()));
  EXPECT_TRUE(!Enrols(Good(vpr_msgs::msg::KIND_QUERY)) && Searches(Good(vpr_msgs::msg::KIND_QUERY)));
  vpr_msgs::msg::Descriptor empty = Good();  // an image with no regions: all-zero, still a descriptor
  empty.words({});
  empty.values({});
  EXPECT_TRUE(ValidateDescriptor(empty, kVocabulary).ok());
  vpr_msgs::msg::Descriptor full = Good();  // every word
  full.words({0, 1, 2, 3, 4, 5, 6, 7});
  full.values(std::vector<float>(16, 0.1f));
  EXPECT_TRUE(ValidateDescriptor(full, kVocabulary).ok());
}

TEST(RequestValidation, NamesEachProblem) {
  vpr_msgs::msg::Descriptor m = Good();
  m.kind(5);
  EXPECT_EQ(Reason(m), "unknown kind 5 (expected 0 = enrol, 1 = query, 2 = map, 3 = ping)");
  m = Good(vpr_msgs::msg::KIND_PING);  // a ping is answered before validation: it is no descriptor
  EXPECT_EQ(Reason(m), "unknown kind 3 (expected 0 = enrol, 1 = query, 2 = map, 3 = ping)");

  m = Good();
  m.vocabulary_id("ffffffff");
  EXPECT_EQ(Reason(m),
            "descriptor made with vocabulary 'ffffffff' but this matcher serves vocabulary '0a1b2c3d'; encode with "
            "the matcher's vocabulary file");

  m = Good();
  m.num_words(9);
  EXPECT_EQ(Reason(m), "descriptor shape V=9 K=2 differs from the vocabulary's V=8 K=2");
  m = Good();
  m.dim(3);
  EXPECT_EQ(Reason(m), "descriptor shape V=8 K=3 differs from the vocabulary's V=8 K=2");

  m = Good();
  m.words({4, 1});
  EXPECT_EQ(Reason(m), "word ids not sorted ascending at position 1 (4 then 1)");
  m = Good();
  m.words({4, 4});
  EXPECT_EQ(Reason(m), "duplicate word id 4 at position 1");
  m = Good();
  m.words({1, 8});
  EXPECT_EQ(Reason(m), "word id 8 at position 1 out of range [0, 8)");
  m = Good();
  m.words({-1, 4});
  EXPECT_EQ(Reason(m), "word id -1 at position 0 out of range [0, 8)");

  m = Good();
  m.values({0.5f, -0.5f, 0.25f});
  EXPECT_EQ(Reason(m), "3 values for 2 words of K=2 (expected 4)");
  m = Good();
  m.words({0, 1, 2, 3, 4, 5, 6, 7, 7});
  EXPECT_EQ(Reason(m), "9 word ids for a vocabulary of V=8");

  m = Good();
  m.values()[2] = std::nanf("");
  EXPECT_EQ(Reason(m), "non-finite value nan at index 2");
  m = Good();
  m.values()[3] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(Reason(m), "non-finite value -inf at index 3");
}

TEST(RequestValidation, BoundsTopKOfQueriesOnly) {
  vpr_msgs::msg::Descriptor q = Good(vpr_msgs::msg::KIND_QUERY);
  q.top_k(kMaxTopK);
  EXPECT_TRUE(ValidateDescriptor(q, kVocabulary).ok());
  q.top_k(kMaxTopK + 1);
  EXPECT_EQ(Reason(q), "top_k 1001 exceeds the limit of 1000");
  vpr_msgs::msg::Descriptor r = Good();
  r.top_k(kMaxTopK + 1);  // ignored for enrolments
  EXPECT_TRUE(ValidateDescriptor(r, kVocabulary).ok());
}

TEST(RequestValidation, RecentFrameExclusionsMustBeNonNegativeAndNameTheSource) {
  vpr_msgs::msg::Descriptor q = Good(vpr_msgs::msg::KIND_QUERY);
  q.exclude_recent_frames(5);
  q.exclude_recent_ns(2000000000);
  EXPECT_TRUE(ValidateDescriptor(q, kVocabulary).ok());
  q.exclude_recent_frames(-1);
  EXPECT_EQ(Reason(q), "exclude_recent_frames -1 is negative (0 = off)");
  q.exclude_recent_frames(0);
  q.exclude_recent_ns(-7);
  EXPECT_EQ(Reason(q), "exclude_recent_ns -7 is negative (0 = off)");
  q.exclude_recent_ns(1);
  q.source("");
  EXPECT_EQ(Reason(q), "a query excluding its own recent frames must name its source");
  vpr_msgs::msg::Descriptor r = Good();
  r.exclude_recent_frames(-1);  // ignored for enrolments
  EXPECT_TRUE(ValidateDescriptor(r, kVocabulary).ok());
}

TEST(RequestValidation, BoundsTheStringsAsTheWireDoes) {
  vpr_msgs::msg::Descriptor m = Good();
  m.source(std::string(256, 's'));
  m.header().frame_id(std::string(256, 'f'));
  m.metadata(std::string(65536, 'm'));
  m.idempotency_key(std::string(256, 'k'));
  EXPECT_TRUE(ValidateDescriptor(m, kVocabulary).ok());
  m.source(std::string(257, 's'));
  EXPECT_EQ(Reason(m), "source name of 257 bytes exceeds the limit of 256");
  m = Good();
  m.header().frame_id(std::string(300, 'f'));
  EXPECT_EQ(Reason(m), "frame_id of 300 bytes exceeds the limit of 256");
  m = Good();
  m.metadata(std::string(65537, 'm'));
  EXPECT_EQ(Reason(m), "metadata of 65537 bytes exceeds the limit of 65536");
  m = Good();
  m.idempotency_key(std::string(257, 'k'));
  EXPECT_EQ(Reason(m), "idempotency key of 257 bytes exceeds the limit of 256");
}

TEST(RequestValidation, DescriptorsMustCarryAWellFormedRegionSignature) {
  vpr_msgs::msg::Descriptor m = Good();
  m.regions().count(2);
  m.regions().code_bytes(1);
  m.regions().boxes({0, 1, 0, 1, 2, 3, 2, 3});
  m.regions().codes({7, 9});
  EXPECT_EQ(Reason(m), "region signature: codes of 1 bytes; this matcher compares hellinger-sign512-v1 codes of 64 bytes");
  m.regions().codes({7});
  EXPECT_EQ(Reason(m), "region signature: 1 code bytes for 2 regions of 1 bytes");
  m.regions().code_bytes(64);
  m.regions().codes(std::vector<uint8_t>(128, 7));
  EXPECT_TRUE(ValidateDescriptor(m, kVocabulary).ok());
  m.regions().boxes({0, 1, 0, 1, 3, 2, 2, 3});  // region 1: rows 3..2
  EXPECT_EQ(Reason(m), "region signature: region 1 has an empty box (rows 3..2, columns 2..3)");
  // A query's too: it is re-ranked with it.
  m.kind(vpr_msgs::msg::KIND_QUERY);
  EXPECT_EQ(Reason(m), "region signature: region 1 has an empty box (rows 3..2, columns 2..3)");
}

TEST(RequestValidation, TakesTheDescriptorOutOfTheMessage) {
  vpr_msgs::msg::Descriptor m = Good();
  const VladDescriptor d = TakeDescriptor(m);
  EXPECT_EQ(d.V, 8);
  EXPECT_EQ(d.K, 2);
  EXPECT_EQ(d.words, (std::vector<WordId>{1, 4}));
  EXPECT_EQ(d.values, (std::vector<float>{0.5f, -0.5f, 0.25f, 1.f}));
  d.Validate();
}

TEST(RequestValidation, StampAndDescription) {
  vpr_msgs::msg::Descriptor m = Good();
  m.header().stamp().sec(2);
  m.header().stamp().nanosec(5);
  EXPECT_EQ(StampNs(m), 2000000005);
  m.header().stamp().sec(-1);
  m.header().stamp().nanosec(999999999);
  EXPECT_EQ(StampNs(m), -1);
  EXPECT_EQ(DescribeRequest(m), "source 'cam0' frame 12 from client 'host-1-abc' (sequence 9)");
  m.metadata("{\"x\":1}");
  m.header().frame_id("front_optical");
  m.regions().count(1);
  m.regions().code_bytes(2);
  m.regions().boxes({1, 3, 0, 2});
  m.regions().codes({5, 6});
  ReferenceInfo info = ReferenceInfoOf(m);
  EXPECT_EQ(info.id, 0u);
  EXPECT_EQ(info.source, "cam0");
  EXPECT_EQ(info.frame, 12);
  EXPECT_EQ(info.stamp_ns, -1);
  EXPECT_EQ(info.frame_id, "front_optical");
  EXPECT_EQ(info.metadata, "{\"x\":1}");
  EXPECT_EQ(info.key, "");  // the database stores the default key
  EXPECT_EQ(info.regions.count, 1);
  EXPECT_EQ(info.regions.boxes, (std::vector<uint8_t>{1, 3, 0, 2}));
  EXPECT_EQ(info.regions.codes, (std::vector<uint8_t>{5, 6}));
  EXPECT_EQ(EffectiveKeyOf(m), "cam0\n12");
  m.idempotency_key("run-3/12");
  EXPECT_EQ(ReferenceInfoOf(m).key, "run-3/12");
  EXPECT_EQ(EffectiveKeyOf(m), "run-3/12");
}

}  // namespace
}  // namespace vpr::matcher
