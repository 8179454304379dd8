// The wire protocol v1 against the real vpr-matcher process over loopback DDS: idempotent retries
// (library and `vpr enrol`), map requests, the request's identity echoed in every answer, two
// matchers answering for one shard as `vpr status` shows them (with an extractor's status), and
// samples over the wire's bounds: a 200 MB descriptor leaves the matcher's memory bounded and it
// keeps answering.
#include <gtest/gtest.h>

#include <fstream>

#include "dds/decode_guard.h"
#include "dds/guid_text.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "dds/wire_version.h"
#include "io/descriptor_file.h"
#include "matcher_fixture.h"

#ifndef VPR_CLI_EXE
#error "VPR_CLI_EXE (the path of vpr) must be defined by the build"
#endif

namespace vpr::matcher_testing {
namespace {

namespace fdds = eprosima::fastdds::dds;

class MatcherWireTest : public MatcherFixture {
 protected:
  client::ClientOptions AllTopics() const {
    client::ClientOptions o = ClientOptions();
    o.topics = {client::RequestTopic::kEnrolments, client::RequestTopic::kQueries, client::RequestTopic::kCommands};
    return o;
  }
  std::unique_ptr<client::MatcherClient> ConnectAll() {
    auto c = std::make_unique<client::MatcherClient>(AllTopics());
    EXPECT_TRUE(c->WaitForMatcher(kTimeout)) << MatcherLog();
    return c;
  }
  int Vpr(const std::vector<std::string>& args, std::string* output) {
    ChildProcess p(VPR_CLI_EXE, args, dir_.File("vpr_" + std::to_string(runs_++) + ".log"));
    const std::optional<int> code = p.WaitExit(kTimeout * 2);
    *output = p.Output();
    return code.value_or(-1);
  }
  int runs_ = 0;
};

client::ReferenceFields Fields(const std::string& source, int64_t frame, int64_t stamp_ns, const std::string& frame_id) {
  client::ReferenceFields f{source, frame, stamp_ns, source + "/" + std::to_string(frame)};
  f.frame_id = frame_id;
  return f;
}

TEST_F(MatcherWireTest, ARetriedEnrolmentGetsTheStoredIdAndAddsNothing) {
  StartMatcher();
  auto c = ConnectAll();
  std::mt19937 rng(41);
  const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  EXPECT_EQ(c->Enrol(d, Fields("robot", 3, 0, "cam"), kTimeout), 1u);
  // The same (source, frame) again, as a retry after a lost answer would send it.
  const vpr_msgs::msg::Answer again = c->WaitAnswer(c->SendEnrol(d, Fields("robot", 3, 0, "cam"), kTimeout), kTimeout);
  EXPECT_EQ(again.kind(), vpr_msgs::msg::ANSWER_ENROLLED) << again.error();
  EXPECT_EQ(again.reference_id(), 1u);
  EXPECT_TRUE(again.duplicate());
  EXPECT_EQ(again.database_size(), 1u);
  EXPECT_EQ(c->Enrol(d, Fields("robot", 3, 0, "cam"), kTimeout), 1u) << "Enrol returns the stored id";
  client::ReferenceFields forced = Fields("robot", 3, 0, "cam");
  forced.allow_duplicate = true;
  EXPECT_EQ(c->Enrol(d, forced, kTimeout), 2u);
  const vpr_msgs::msg::MatcherStatus s = c->WaitForStatus(
      [](const vpr_msgs::msg::MatcherStatus& m) { return m.duplicates() == 2 && m.enrolments() == 2; }, kTimeout);
  EXPECT_EQ(s.database_size(), 2u);
  EXPECT_EQ(s.rejected(), 0u);

  // `vpr enrol` of a file twice: the second run stores nothing and says so.
  DescriptorSet refs{vocabulary_.id, "global", vocabulary_.V, vocabulary_.K, {}, {}, "", {}};
  for (int i = 0; i < 4; ++i) {
    refs.names.push_back("img" + std::to_string(i) + ".jpg");
    refs.descriptors.push_back(RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng));
  }
  WriteDescriptorSet(dir_.File("run.vdesc"), refs);
  const std::vector<std::string> enrol = {"enrol", "--descriptors", dir_.File("run.vdesc"), "--domain",
                                          std::to_string(domain_), "--timeout-ms", "15000"};
  std::string out;
  ASSERT_EQ(Vpr(enrol, &out), 0) << out;
  EXPECT_NE(out.find("enrolled 4 references as source 'run' into matcher 'test-matcher' (ids 3..6); database size 6"),
            std::string::npos)
      << out;
  ASSERT_EQ(Vpr(enrol, &out), 0) << out;
  EXPECT_NE(out.find("(ids 3..6); 4 were already stored (answered with their existing ids, nothing added); "
                     "database size 6"),
            std::string::npos)
      << out;
  std::vector<std::string> forced_enrol = enrol;
  forced_enrol.push_back("--allow-duplicate");
  ASSERT_EQ(Vpr(forced_enrol, &out), 0) << out;
  EXPECT_NE(out.find("(ids 7..10); database size 10"), std::string::npos) << out;
}

TEST_F(MatcherWireTest, AnswersCarryTheRequestsIdentityAndMapRequestsEnrolOnce) {
  StartMatcher({"--top-k", "3", "--decide-on", "cosine", "--threshold", "0.5"});
  auto c = ConnectAll();
  std::mt19937 rng(42);
  std::map<ReferenceId, VladDescriptor> refs;
  for (int f = 0; f < 8; ++f) {
    refs[f + 1] = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
    ASSERT_EQ(c->Enrol(refs[f + 1], Fields("mapper", f, 1700000000000000000 + f, "mapper_cam"), kTimeout),
              static_cast<ReferenceId>(f + 1));
  }
  // A query: its identity comes back with the answer, the matches with their references' stamps and frame ids.
  const VladDescriptor near5 = Perturbed(refs[5], 0.02f, rng);
  const client::QueryAnswer q = c->Query(near5, {}, kTimeout, Fields("robot", 90, 1700000000123456789, "front"));
  EXPECT_EQ(q.source, "robot");
  EXPECT_EQ(q.frame, 90);
  EXPECT_EQ(q.stamp_ns, 1700000000123456789);
  EXPECT_EQ(q.frame_id, "front");
  ASSERT_EQ(q.matches.size(), 3u);
  const std::vector<ExpectedMatch> expected = ExpectedTopK(near5, refs, 3);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(q.matches[r].reference_id, expected[r].id);
    EXPECT_EQ(q.matches[r].stamp_ns, 1700000000000000000 + static_cast<int64_t>(expected[r].id) - 1);
    EXPECT_EQ(q.matches[r].frame_id, "mapper_cam");
    EXPECT_EQ(q.matches[r].cosine, q.matches[r].score);
  }
  EXPECT_EQ(q.decided_on, "cosine");
  EXPECT_EQ(q.decision_value, q.matches[0].score);
  EXPECT_EQ(q.known_place, q.matches[0].score >= 0.5f);

  // A map request: the same matches (nothing enrolled since), then enrolled as reference 9.
  const client::QueryAnswer m = c->Map(near5, {}, Fields("robot", 91, 1700000001000000000, "front"), false, kTimeout);
  ASSERT_EQ(m.matches.size(), 3u);
  for (size_t r = 0; r < 3; ++r) EXPECT_EQ(m.matches[r].reference_id, expected[r].id);
  EXPECT_TRUE(m.enrolled);
  EXPECT_EQ(m.reference_id, 9u);
  EXPECT_FALSE(m.duplicate);
  EXPECT_EQ(m.frame, 91);
  EXPECT_EQ(m.frame_id, "front");
  EXPECT_EQ(m.database_size, 9u);
  // Retried: not enrolled twice, and answered as the first try was (its own reference left out).
  const client::QueryAnswer retry =
      c->Map(near5, {}, Fields("robot", 91, 1700000001000000000, "front"), false, kTimeout);
  EXPECT_FALSE(retry.enrolled);
  EXPECT_TRUE(retry.duplicate);
  EXPECT_EQ(retry.reference_id, 9u);
  ASSERT_EQ(retry.matches.size(), 3u);
  for (size_t r = 0; r < 3; ++r) EXPECT_EQ(retry.matches[r].reference_id, expected[r].id);
  // enrol_new_only: the place of reference 2 is known, so nothing is enrolled.
  const client::QueryAnswer known =
      c->Map(Perturbed(refs[2], 0.01f, rng), {}, Fields("robot", 92, 0, "front"), true, kTimeout);
  EXPECT_TRUE(known.known_place);
  EXPECT_FALSE(known.enrolled);
  EXPECT_EQ(known.database_size, 9u);
  // The enrolled frame is a reference like any other, found by the next robot.
  const client::QueryAnswer later = c->Query(Perturbed(near5, 0.005f, rng), {}, kTimeout);
  EXPECT_TRUE(later.matches[0].reference_id == 9u || later.matches[0].reference_id == 5u);
  const vpr_msgs::msg::MatcherStatus s = c->WaitForStatus(
      [](const vpr_msgs::msg::MatcherStatus& st) { return st.queries() == 5 && st.enrolments() == 9; }, kTimeout);
  EXPECT_EQ(s.duplicates(), 1u);
}

// An ExtractorStatus as an extractor publishes it (latched), from a participant of the test.
class FakeExtractor {
 public:
  explicit FakeExtractor(int domain) : participant_(dds::DdsOptions{domain, "", "loopback"}, "test-extractor") {
    fdds::Topic* t = participant_.GetTopic(dds::Topics().extractor_status,
                                           dds::WriterType<vpr_msgs::msg::ExtractorStatus>());
    writer_ = participant_.CreateWriter(t, dds::StatusWriterQos());
    vpr_msgs::msg::ExtractorStatus s;
    s.wire_version(dds::kWireVersion);
    s.client_id("vpr-extractor-test-1");
    s.uptime_ms(1234);
    vpr_msgs::msg::InputStatus in;
    in.source("front");
    in.role("query");
    in.received(40);
    in.encoded(38);
    in.published(38);
    in.dropped(2);
    in.rate_hz(1.5f);
    in.last_error("queue full");
    s.inputs({in});
    EXPECT_TRUE(writer_->write(&s));
  }
  std::string participant() const { return dds::GuidPrefixText(participant_.get()->guid().guidPrefix); }

 private:
  dds::Participant participant_;
  fdds::DataWriter* writer_ = nullptr;
};

TEST_F(MatcherWireTest, StatusShowsEveryMatcherWithItsParticipantAndWarnsWhenTwoShareAShard) {
  // Two unsharded matchers on one domain: both are shard 0 of 1, both answer every request.
  StartMatcher({}, "a.log");
  std::unique_ptr<ChildProcess> first = std::move(matcher_);
  matcher_id_ = "second-matcher";
  StartMatcher({}, "b.log");
  FakeExtractor extractor(domain_);
  client::MatcherClient c(ClientOptions());
  const std::vector<vpr_msgs::msg::MatcherStatus> both =
      c.WaitForStatuses([](const std::vector<vpr_msgs::msg::MatcherStatus>& s) { return s.size() == 2; }, kTimeout);
  const std::vector<client::HeardMatcher> heard = c.MatcherStatuses();
  ASSERT_EQ(heard.size(), 2u);
  EXPECT_NE(heard[0].participant, heard[1].participant);
  for (const client::HeardMatcher& h : heard)
    EXPECT_EQ(h.participant, h.status.participant()) << "the status names the participant that wrote it";

  std::string out;
  // The first status ends the wait for shard 0; the other matcher and the extractor must be heard
  // within --listen-ms, which the default 1 s does not always give a loaded CI machine.
  ASSERT_EQ(Vpr({"status", "--domain", std::to_string(domain_), "--timeout-ms", "15000", "--listen-ms", "5000"}, &out),
            0)
      << out;
  std::string test_matcher_participant, second_participant;
  for (const client::HeardMatcher& h : heard)
    (h.status.matcher_id() == "test-matcher" ? test_matcher_participant : second_participant) = h.participant;
  EXPECT_NE(out.find("matcher second-matcher shard 0 of 1 participant " + second_participant + ": "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("matcher test-matcher shard 0 of 1 participant " + test_matcher_participant + ": "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("warning: 2 matchers answer as shard 0 of 1: 'second-matcher' (participant " +
                     second_participant + "), 'test-matcher' (participant " + test_matcher_participant +
                     "); clients take whichever answers first"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("extractor vpr-extractor-test-1 participant " + extractor.participant() +
                     ": 1 inputs, uptime_ms 1234\n  front (query): received 40, encoded 38, published 38, "
                     "confirmed 0, dropped 2, lost 0, failed 0, rejected 0, 1.50 Hz, last error: queue full\n"),
            std::string::npos)
      << out;
  first->Terminate();
}

// A writer that does not check: the generated type support without its bounds (unbounded, sized by
// the sample), as a peer built from another IDL, or a hostile one, would write.
class UncheckedDescriptorType : public vpr_msgs::msg::DescriptorPubSubType {
 public:
  UncheckedDescriptorType() { m_typeSize = 4096; }
  bool is_bounded() const override { return false; }
};

// VmHWM / VmRSS of process `pid`, in kB.
int64_t MemoryKb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::stoll(line.substr(field.size() + 1));
  return -1;
}

TEST_F(MatcherWireTest, AnOversizedSampleLeavesTheMatchersMemoryBoundedAndItKeepsAnswering) {
  StartMatcher();
  auto c = ConnectAll();
  std::mt19937 rng(43);
  const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  ASSERT_EQ(c->Enrol(d, Fields("cam", 0, 0, ""), kTimeout), 1u);
  const int64_t hwm_before = MemoryKb(matcher_->pid(), "VmHWM");
  ASSERT_GT(hwm_before, 0);

  client::EventSignal signal;
  client::EndpointListener matched(signal);
  dds::Participant rogue(dds::DdsOptions{domain_, "", "loopback"}, "test-rogue-writer");
  fdds::DataWriter* writer =
      rogue.CreateWriter(rogue.GetTopic(dds::Topics().enrolments, fdds::TypeSupport(new UncheckedDescriptorType())),
                         dds::ReliableWriterQos(), &matched);
  ASSERT_TRUE(signal.WaitUntil(std::chrono::steady_clock::now() + kTimeout, [&] { return matched.matched() > 0; }))
      << "the rogue writer never matched the matcher";
  // 200 MB of values (50 million floats): 44 times the most a Descriptor may be (4.6 MB).
  {
    vpr_msgs::msg::Descriptor big = client::EnrolmentMessage(d, vocabulary_.id, Fields("rogue", 1, 0, ""));
    big.client_id("rogue");
    big.sequence_number(1);
    big.values().assign(50000000, 0.5f);
    EXPECT_TRUE(writer->write(&big)) << "an unchecked writer sends it";
  }
  // Within the size bound but over a field's bound: refused by the matcher's check, with the reason.
  vpr_msgs::msg::Descriptor wide = client::QueryMessage(d, vocabulary_.id, {}, Fields("rogue", 2, 0, ""));
  wide.kind(vpr_msgs::msg::KIND_ENROL);
  wide.client_id("rogue");
  wide.sequence_number(2);
  wide.include_sources(std::vector<std::string>(100, "src"));
  EXPECT_TRUE(writer->write(&wide));
  // And a well-formed enrolment from the same writer after them is taken as any other.
  vpr_msgs::msg::Descriptor ok = client::EnrolmentMessage(d, vocabulary_.id, Fields("rogue", 3, 0, ""));
  ok.client_id("rogue");
  ok.sequence_number(3);
  EXPECT_TRUE(writer->write(&ok));
  // Both counted as refused samples; the one over the size bound never reached the application.
  vpr_msgs::msg::MatcherStatus s;
  try {
    s = c->WaitForStatus(
        [](const vpr_msgs::msg::MatcherStatus& m) { return m.refused_samples() >= 2 && m.database_size() == 2; },
        kTimeout);
  } catch (const Error& e) {
    FAIL() << e.what() << "\nmatcher log:\n" << MatcherLog();
  }
  EXPECT_EQ(s.refused_samples(), 2u) << MatcherLog();
  EXPECT_EQ(s.database_size(), 2u) << "only the well-formed one added";
  EXPECT_EQ(s.rejected(), 0u);
  const std::string log = MatcherLog();
  EXPECT_NE(log.find("vpr: Fast DDS dropped a sample larger than its type's maximum (1 so far): Change payload size "
                     "of '200"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("refused a sample from client 'rogue' (sequence 2): the sample could not be decoded: field "
                     "'include_sources': 100 entries, over the bound of 64"),
            std::string::npos)
      << log;
  // Memory: the 200 MB were never allocated (the peak grew by less than a third of them).
  const int64_t hwm_after = MemoryKb(matcher_->pid(), "VmHWM");
  std::cout << "[ measured ] vpr-matcher VmHWM " << hwm_before << " kB before the 200 MB sample, " << hwm_after
            << " kB after; VmRSS " << MemoryKb(matcher_->pid(), "VmRSS") << " kB" << std::endl;
  EXPECT_LT(hwm_after - hwm_before, 64 * 1024) << "kB";
  // And it keeps answering, exactly.
  EXPECT_EQ(c->Query(d, {}, kTimeout).matches.front().reference_id, 1u);
  EXPECT_EQ(c->Enrol(RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng), Fields("cam", 1, 0, ""), kTimeout), 3u);
  // The library's own writer refuses a sample over a bound before it leaves, naming the field.
  vpr_msgs::msg::Descriptor over = client::QueryMessage(d, vocabulary_.id, {}, Fields("cam", 3, 0, ""));
  over.include_sources(std::vector<std::string>(65, "src"));
  EXPECT_VPR_ERROR(c->SendDescriptor(over, kTimeout), "could not send descriptor",
                   "field 'include_sources': 65 entries, over the bound of 64");
}

}  // namespace
}  // namespace vpr::matcher_testing
