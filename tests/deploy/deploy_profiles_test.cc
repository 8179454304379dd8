// The Fast DDS profiles shipped in deploy/dds/ load, and each participant profile runs exactly the
// transports it lists: loopback and the discovery-server profiles by creating a vpr::dds::Participant
// (everything they open is on 127.0.0.1 or shared memory); lan only as QoS read from the XML,
// never as a participant (it would announce itself on the machine's network).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <memory>
#include <sstream>

#include "deploy_testing.h"
#include "dds/participant.h"

namespace vpr::deploy_testing {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;      // transport descriptors, discovery servers
namespace rtps2 = eprosima::fastrtps::rtps;    // GUIDs, locators, discovery protocol
using eprosima::fastrtps::types::ReturnCode_t;

constexpr uint32_t k4MiB = 4194304, k16MiB = 16777216;

// The UDPv4 and SHM descriptors of `qos`, checked to be the only transports.
struct Transports {
  std::shared_ptr<rtps::UDPv4TransportDescriptor> udp;
  std::shared_ptr<rtps::SharedMemTransportDescriptor> shm;
};
Transports OnlyUdpAndShm(const fdds::DomainParticipantQos& qos) {
  Transports t;
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
  for (const auto& d : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) t.udp = u;
    if (auto s = std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d)) t.shm = s;
  }
  EXPECT_TRUE(t.udp && t.shm) << "expected one UDPv4 and one SHM transport";
  return t;
}

std::string Prefix(const rtps2::GuidPrefix_t& p) {
  std::ostringstream s;
  s << p;
  return s.str();
}

std::string Locator(const rtps2::Locator_t& l) {
  return rtps2::IPLocator::toIPv4string(l) + ":" + std::to_string(l.port);
}

TEST(Profiles, LoopbackParticipantRunsOnlyLoopbackUdpAndSharedMemory) {
  dds::Participant p(dds::DdsOptions{11, ProfilesFile("loopback.xml"), "loopback"}, "deploy-test-loopback");
  ASSERT_TRUE(p.UsesProfileTransportsOnly());
  const Transports t = OnlyUdpAndShm(p.get()->get_qos());
  ASSERT_TRUE(t.udp && t.shm);
  EXPECT_EQ(t.udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(t.udp->receiveBufferSize, k4MiB);
  EXPECT_EQ(t.udp->maxInitialPeersRange, 32u);  // a fifth participant of a host is announced to too
  EXPECT_EQ(t.shm->segment_size(), k16MiB);
}

TEST(Profiles, SingleTransportProfilesRunOnlyTheirTransport) {
  dds::Participant udp(dds::DdsOptions{14, ProfilesFile("loopback_single_transport.xml"), "loopback_udp"},
                       "deploy-test-loopback-udp");
  dds::Participant shm(dds::DdsOptions{15, ProfilesFile("loopback_single_transport.xml"), "loopback_shm"},
                       "deploy-test-loopback-shm");
  for (dds::Participant* p : {&udp, &shm}) ASSERT_TRUE(p->UsesProfileTransportsOnly());
  const auto& udp_transports = udp.get()->get_qos().transport().user_transports;
  ASSERT_EQ(udp_transports.size(), 1u);
  const auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(udp_transports.front());
  ASSERT_TRUE(u);
  EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(u->maxInitialPeersRange, 32u);
  const auto& shm_transports = shm.get()->get_qos().transport().user_transports;
  ASSERT_EQ(shm_transports.size(), 1u);
  const auto s = std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(shm_transports.front());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->segment_size(), k16MiB);
}

TEST(Profiles, LanLoadsWithEveryInterfaceSharedMemoryLargeBuffersAndItsPeers) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(ProfilesFile("lan.xml")), ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("lan", qos), ReturnCode_t::RETCODE_OK);
  const Transports t = OnlyUdpAndShm(qos);
  ASSERT_TRUE(t.udp && t.shm);
  EXPECT_TRUE(t.udp->interfaceWhiteList.empty()) << "lan uses every interface as shipped";
  EXPECT_EQ(t.udp->sendBufferSize, k4MiB);
  EXPECT_EQ(t.udp->receiveBufferSize, k4MiB);
  EXPECT_EQ(t.shm->segment_size(), k16MiB);

  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(builtin.discovery_config.discoveryProtocol, rtps2::DiscoveryProtocol_t::SIMPLE);
  EXPECT_EQ(t.udp->maxInitialPeersRange, 10u);
  // Fast DDS announces only to the initial peers once there are any: the multicast group is listed
  // so that same-subnet discovery still works, then this host, then the matcher host placeholder.
  std::vector<std::string> peers;
  for (const auto& l : builtin.initialPeersList) peers.push_back(rtps2::IPLocator::toIPv4string(l));
  EXPECT_EQ(peers, (std::vector<std::string>{"239.255.0.1", "127.0.0.1", "198.51.100.10"}));
  // Shipped with multicast discovery: no explicit metatraffic unicast locator (that is the
  // commented-out unicast-only variant).
  EXPECT_TRUE(builtin.metatrafficUnicastLocatorList.empty());

  using eprosima::fastrtps::xmlparser::XMLP_ret;
  using eprosima::fastrtps::xmlparser::XMLProfileManager;
  eprosima::fastrtps::PublisherAttributes writer;
  ASSERT_EQ(XMLProfileManager::fillPublisherAttributes("lan_reliable_writer", writer), XMLP_ret::XML_OK);
  EXPECT_EQ(writer.times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 100000000));
  EXPECT_EQ(writer.times.nackResponseDelay, eprosima::fastrtps::Duration_t(0, 5000000));
  eprosima::fastrtps::SubscriberAttributes reader;
  ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes("lan_reliable_reader", reader), XMLP_ret::XML_OK);
  EXPECT_EQ(reader.times.heartbeatResponseDelay, eprosima::fastrtps::Duration_t(0, 5000000));
}

TEST(Profiles, DsServerParticipantIsAServerWithServerZerosPrefixOnLoopback) {
  const DiscoveryServerProfiles& ds = DiscoveryServerProfiles::Get();
  dds::Participant p(dds::DdsOptions{12, ds.path, "ds_server"}, "deploy-test-ds-server");
  ASSERT_TRUE(p.UsesProfileTransportsOnly());
  const fdds::DomainParticipantQos qos = p.get()->get_qos();
  const Transports t = OnlyUdpAndShm(qos);
  ASSERT_TRUE(t.udp && t.shm);
  EXPECT_EQ(t.udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol, rtps2::DiscoveryProtocol_t::SERVER);
  EXPECT_EQ(Prefix(p.get()->guid().guidPrefix), kServerZeroPrefix);
  const auto& meta = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  ASSERT_EQ(meta.size(), 1u);
  EXPECT_EQ(Locator(*meta.begin()), "127.0.0.1:" + std::to_string(ds.port));
}

TEST(Profiles, DsClientParticipantIsAClientOfServerZeroOnLoopback) {
  const DiscoveryServerProfiles& ds = DiscoveryServerProfiles::Get();
  // With no server running it only tries to reach 127.0.0.1:<port>.
  dds::Participant p(dds::DdsOptions{13, ds.path, "ds_client"}, "deploy-test-ds-client");
  ASSERT_TRUE(p.UsesProfileTransportsOnly());
  const fdds::DomainParticipantQos qos = p.get()->get_qos();
  const Transports t = OnlyUdpAndShm(qos);
  ASSERT_TRUE(t.udp && t.shm);
  EXPECT_EQ(t.udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  const auto& discovery = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(discovery.discoveryProtocol, rtps2::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(discovery.m_DiscoveryServers.size(), 1u);
  const auto& server = discovery.m_DiscoveryServers.front();
  EXPECT_EQ(Prefix(server.guidPrefix), kServerZeroPrefix);
  ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(Locator(*server.metatrafficUnicastLocatorList.begin()), "127.0.0.1:" + std::to_string(ds.port));
  // Its own discovery locator is explicit unicast on loopback: no multicast group joined.
  const auto& own = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  ASSERT_EQ(own.size(), 1u);
  EXPECT_EQ(rtps2::IPLocator::toIPv4string(*own.begin()), "127.0.0.1");
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
}

}  // namespace
}  // namespace vpr::deploy_testing
