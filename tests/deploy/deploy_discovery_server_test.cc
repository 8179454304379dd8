// Discovery through Debian's fast-discovery-server (fastdds-tools), as docs/deployment.md runs it:
// `fast-discovery-server -i 0 -l 127.0.0.1 -p PORT`, and two vpr participants with the ds_client
// profile of deploy/dds/discovery_server.xml (its port rewritten to PORT). Clients announce
// themselves only to the server, so the Descriptor can only get through if the server relays them.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "dds/decode_guard.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "deploy_testing.h"
#include "testing/child_process.h"

namespace vpr::deploy_testing {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Millis = std::chrono::milliseconds;
using eprosima::fastrtps::types::ReturnCode_t;
const Millis kTimeout(20000);

// Counts matches of a writer or a reader and keeps the descriptors it reads.
class Endpoint : public fdds::DataWriterListener, public fdds::DataReaderListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override { Matched(s.current_count); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    Matched(s.current_count);
  }
  void on_data_available(fdds::DataReader* reader) override {
    vpr_msgs::msg::Descriptor d;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(d);
      cv_.notify_all();
    }
  }
  bool WaitMatched(Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_ > 0; });
  }
  bool WaitSamples(size_t n, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return received_.size() >= n; });
  }
  std::vector<vpr_msgs::msg::Descriptor> Received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  void Matched(int count) {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = count;
    cv_.notify_all();
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  int matched_ = 0;
  std::vector<vpr_msgs::msg::Descriptor> received_;
};

TEST(DiscoveryServer, TwoDsClientsExchangeADescriptorThroughFastDiscoveryServer) {
  const std::string server_exe = VPR_FAST_DISCOVERY_SERVER;
  if (server_exe.empty()) GTEST_SKIP() << "fast-discovery-server not found (Debian package fastdds-tools)";
  const DiscoveryServerProfiles& ds = DiscoveryServerProfiles::Get();
  // The server runs the project's ds_server profile (-x profile@file: loopback UDP + SHM only);
  // -i/-l/-p are the documented command line and agree with that profile.
  vpr::testing::ChildProcess server(
      server_exe, {"-i", "0", "-l", "127.0.0.1", "-p", std::to_string(ds.port), "-x", "ds_server@" + ds.path});
  // The banner ends with the address line; the type and prefix lines come before it.
  ASSERT_TRUE(server.WaitForOutput("Server Addresses:", kTimeout)) << server.Output();
  EXPECT_NE(server.Output().find("Participant Type:   SERVER"), std::string::npos) << server.Output();
  EXPECT_NE(server.Output().find(std::string("Server GUID prefix: ") + kServerZeroPrefix), std::string::npos)
      << server.Output();
  EXPECT_NE(server.Output().find("UDPv4:[127.0.0.1]:" + std::to_string(ds.port)), std::string::npos) << server.Output();

  // Any domain: Fast DDS 2.9's server relays clients whatever their domain id (measured: clients on
  // domains 42 and 43 of one server matched), so the port is what isolates this test.
  const int domain = 1 + static_cast<int>(::getpid() % 232);
  Endpoint writer_end, reader_end;
  {
    dds::Participant sender(dds::DdsOptions{domain, ds.path, "ds_client"}, "deploy-test-ds-sender");
    dds::Participant receiver(dds::DdsOptions{domain, ds.path, "ds_client"}, "deploy-test-ds-receiver");
    ASSERT_TRUE(sender.UsesProfileTransportsOnly());
    ASSERT_TRUE(receiver.UsesProfileTransportsOnly());
    // A topic name of this run: nothing else on the host can match it.
    const std::string topic = dds::Topics().queries + "_deploy_" + std::to_string(::getpid());
    fdds::DataWriter* writer = sender.CreateWriter(
        sender.GetTopic(topic, dds::WriterType<vpr_msgs::msg::Descriptor>()), dds::ReliableWriterQos(), &writer_end);
    fdds::DataReader* reader = receiver.CreateReader(
        receiver.GetTopic(topic, dds::ReaderType<vpr_msgs::msg::Descriptor>()),
        dds::ReliableReaderQos(dds::kQueryReaderSamples), &reader_end);
    const auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE(writer_end.WaitMatched(kTimeout)) << server.Output();
    ASSERT_TRUE(reader_end.WaitMatched(kTimeout)) << server.Output();
    std::cout << "[ measured ] two ds_client participants matched through fast-discovery-server in "
              << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() << " ms"
              << std::endl;

    vpr_msgs::msg::Descriptor d;
    d.wire_version(dds::kWireVersion);
    d.client_id("deploy-test");
    d.sequence_number(7);
    d.source("ds_cam");
    d.frame(42);
    d.vocabulary_id("0badc0de");
    d.num_words(4);
    d.dim(2);
    d.kind(vpr_msgs::msg::KIND_QUERY);
    d.words({1, 3});
    d.values({0.5f, -0.5f, 0.25f, 0.75f});
    ASSERT_TRUE(writer->write(&d));
    ASSERT_TRUE(reader_end.WaitSamples(1, kTimeout));
    const std::vector<vpr_msgs::msg::Descriptor> got = reader_end.Received();
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].client_id(), "deploy-test");
    EXPECT_EQ(got[0].sequence_number(), 7u);
    EXPECT_EQ(got[0].source(), "ds_cam");
    EXPECT_EQ(got[0].frame(), 42);
    EXPECT_EQ(got[0].vocabulary_id(), "0badc0de");
    EXPECT_EQ(got[0].words(), (std::vector<int32_t>{1, 3}));
    EXPECT_EQ(got[0].values(), (std::vector<float>{0.5f, -0.5f, 0.25f, 0.75f}));
    writer->set_listener(nullptr);
    reader->set_listener(nullptr);
  }
  EXPECT_EQ(server.Interrupt(), 0) << server.Output();
}

}  // namespace
}  // namespace vpr::deploy_testing
