// Two maps on one DDS domain (--namespace, docs/dds.md "ROS 2"): two vpr-matcher processes started
// with --namespace fleet_a and --namespace /fleet_b/ on the same domain never hear each other's
// clients. Each client reaches only the matcher of its namespace (its answers name that matcher and
// that database), `vpr status --namespace` lists only that matcher, and a client without a namespace
// finds none.
#include <gtest/gtest.h>

#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

class MatcherNamespaceTest : public MatcherFixture {
 protected:
  std::unique_ptr<ChildProcess> StartIn(const std::string& ns, const std::string& id) {
    return std::make_unique<ChildProcess>(
        VPR_MATCHER_EXE,
        std::vector<std::string>{"--vocab", vocabulary_.path, "--domain", std::to_string(domain_), "--id", id,
                                 "--status-period-ms", "100", "--namespace", ns},
        dir_.File(id + ".log"));
  }
  std::unique_ptr<client::MatcherClient> ConnectIn(const std::string& ns) {
    client::ClientOptions o = ClientOptions();
    o.dds.topic_namespace = ns;
    return std::make_unique<client::MatcherClient>(o);
  }
  // `vpr status` in namespace `ns` ("" = none): its output (it exits 0 when it heard a matcher).
  std::string Status(const std::string& ns, int timeout_ms, int* exit_code) {
    std::vector<std::string> args{
        "status",      "--domain", std::to_string(domain_), "--timeout-ms", std::to_string(timeout_ms),
        "--listen-ms", "300"};
    if (!ns.empty()) args.insert(args.end(), {"--namespace", ns});
    ChildProcess status(VPR_CLI_EXE, args, dir_.File("status.log"));
    const std::optional<int> code = status.WaitExit(kTimeout);
    *exit_code = code.value_or(-1);
    return status.Output();
  }
};

TEST_F(MatcherNamespaceTest, TwoMatchersInTwoNamespacesOnOneDomainDoNotHearEachOther) {
  std::unique_ptr<ChildProcess> a = StartIn("fleet_a", "matcher-a");
  std::unique_ptr<ChildProcess> b = StartIn("/fleet_b/", "matcher-b");  // the slashes are dropped: rt/fleet_b/vpr/...
  auto client_a = ConnectIn("fleet_a");
  auto client_b = ConnectIn("fleet_b");
  ASSERT_TRUE(client_a->WaitForMatcher(kTimeout)) << a->Output();
  ASSERT_TRUE(client_b->WaitForMatcher(kTimeout)) << b->Output();

  // Map a gets one place, map b two; each query names the matcher and database that answered it.
  std::mt19937 rng(5);
  const VladDescriptor place_a = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  const VladDescriptor place_b1 = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  const VladDescriptor place_b2 = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  EXPECT_EQ(client_a->Enrol(place_a, "robot_a", 0, 1, "", kTimeout), 1u);
  EXPECT_EQ(client_b->Enrol(place_b1, "robot_b", 0, 1, "", kTimeout), 1u) << "map b numbers its own references";
  EXPECT_EQ(client_b->Enrol(place_b2, "robot_b", 1, 2, "", kTimeout), 2u);

  client::QueryOptions k3;
  k3.k = 3;
  const client::QueryAnswer in_a = client_a->Query(place_b1, k3, kTimeout);
  EXPECT_EQ(in_a.matcher_id, "matcher-a");
  EXPECT_EQ(in_a.database_size, 1u);
  ASSERT_EQ(in_a.matches.size(), 1u) << "only map a's one place";
  EXPECT_EQ(in_a.matches[0].source, "robot_a");
  const client::QueryAnswer in_b = client_b->Query(place_a, k3, kTimeout);
  EXPECT_EQ(in_b.matcher_id, "matcher-b");
  EXPECT_EQ(in_b.database_size, 2u);
  ASSERT_EQ(in_b.matches.size(), 2u);
  for (const client::MatchInfo& m : in_b.matches) EXPECT_EQ(m.source, "robot_b");

  // The statuses each namespace carries: one matcher each.
  int code = -1;
  const std::string status_a = Status("fleet_a", 5000, &code);
  EXPECT_EQ(code, 0) << status_a;
  EXPECT_NE(status_a.find("matcher matcher-a "), std::string::npos) << status_a;
  EXPECT_EQ(status_a.find("matcher-b"), std::string::npos) << status_a;
  const std::string status_b = Status("fleet_b", 5000, &code);
  EXPECT_EQ(code, 0) << status_b;
  EXPECT_NE(status_b.find("matcher matcher-b "), std::string::npos) << status_b;
  EXPECT_EQ(status_b.find("matcher-a"), std::string::npos) << status_b;

  // No namespace is a third, empty one.
  auto root = ConnectIn("");
  EXPECT_FALSE(root->WaitForMatcher(Millis(1500))) << "a client without --namespace reached a namespaced matcher";
  const std::string status_root = Status("", 1500, &code);
  EXPECT_NE(code, 0) << status_root;
  EXPECT_EQ(status_root.find("matcher-a"), std::string::npos) << status_root;
  EXPECT_EQ(status_root.find("matcher-b"), std::string::npos) << status_root;

  EXPECT_EQ(a->Interrupt(), 0) << a->Output();
  EXPECT_EQ(b->Interrupt(), 0) << b->Output();
}

}  // namespace
}  // namespace vpr::matcher_testing
