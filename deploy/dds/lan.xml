<?xml version="1.0" encoding="UTF-8" ?>
<!-- vpr LAN profile (Fast DDS 2.9): vpr-extractor on a robot, vpr-matcher on another machine.
     Use it on BOTH machines, same DDS domain: the services' options dds-profiles /etc/vpr/lan.xml and
     dds-profile lan (or VPR_DDS_PROFILES=/etc/vpr/lan.xml). docs/deployment.md walks through it.
     (XML comments cannot hold two dashes, so the options are written here without theirs.)

     What to edit before use:
     1. initialPeersList: replace the placeholder 198.51.100.10 with the other machine's address (on
        the robot: the matcher host; on the matcher host: a robot, or drop it and let the robots
        call in: one direction is enough, the contacted side answers).
     2. Optionally interfaceWhiteList: restrict DDS to one network interface.
     3. Multicast. Fast DDS sends its discovery announcements only to the initial peers once that
        list is not empty, so the list names the standard multicast group 239.255.0.1 (port 0 =
        7400 + 250 * domain) explicitly: as shipped, participants on the same subnet still find
        each other by multicast, and the matcher host by unicast. For unicast-only discovery
        (networks that drop multicast, Wi-Fi, or to keep DDS traffic off other machines): delete the
        239.255.0.1 peer and uncomment metatrafficUnicastLocatorList below (an explicit metatraffic
        unicast locator replaces the multicast listening locator); then every pair of hosts must be
        linked by an initial peer in at least one direction.

     Ports (UDP, domain d, participant index i = 0, 1, ... per process on a host):
       discovery multicast 7400 + 250 d, discovery unicast 7410 + 250 d + 2 i,
       user data unicast 7411 + 250 d + 2 i. Open these between the machines.

     Large samples: descriptors are ~100 KB (V x K floats, e.g. 128 x 384 x 4 bytes = 196 KB dense),
     camera images 1-6 MB. Socket buffers of 4 MiB hold a burst of them; Linux caps the request at
     net.core.rmem_max / wmem_max (default 208 KiB!):
       sysctl -w net.core.rmem_max=4194304 net.core.wmem_max=4194304
     (persist in /etc/sysctl.d/60-vpr-dds.conf). Same-host peers use shared memory instead. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vpr_udp_lan</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <!-- An initial peer without a port is contacted on the ports of participant indices
           0 .. maxInitialPeersRange - 1 (default 4): 10 covers a robot running several DDS
           processes (camera driver, ROS 2 nodes, vpr-extractor, vpr status). -->
      <maxInitialPeersRange>10</maxInitialPeersRange>
      <!-- No whitelist: every interface of the machine. To use one interface only:
      <interfaceWhiteList><address>192.168.1.20</address></interfaceWhiteList>
      (this machine's address on the robot network; add 127.0.0.1 too for local tools over UDP) -->
    </transport_descriptor>
    <transport_descriptor>
      <!-- Same-host peers (vpr status, a local camera driver under Fast DDS) over shared memory. -->
      <transport_id>vpr_shm_lan</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="lan">
    <rtps>
      <userTransports>
        <transport_id>vpr_udp_lan</transport_id>
        <transport_id>vpr_shm_lan</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <initialPeersList>
          <!-- the subnet's multicast discovery group (delete for unicast-only discovery) -->
          <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
          <!-- same-host processes (a camera driver, vpr status) even where lo has no multicast -->
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          <!-- replace with the matcher host (198.51.100.10 is a documentation address, RFC 5737) -->
          <locator><udpv4><address>198.51.100.10</address></udpv4></locator>
        </initialPeersList>
        <!-- Unicast-only discovery: uncomment, with this machine's own address (port 0 = the
             well-known port of this participant's index):
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>192.168.1.20</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        -->
      </builtin>
    </rtps>
  </participant>

  <!-- Reliable ~100 KB samples across a network: a heartbeat every 100 ms (default 3 s) so a lost
       fragment is repaired within a heartbeat instead of seconds, and prompt NACK handling. The vpr
       services build their writer/reader QoS in code (idl/dds/qos.cc: 100 ms heartbeat on the
       reliable writers); these profiles give other Fast DDS programs on the robot network (ROS 2
       nodes loading this file through FASTRTPS_DEFAULT_PROFILES_FILE) the same timing. -->
  <data_writer profile_name="lan_reliable_writer" is_default_profile="true">
    <times>
      <initialHeartbeatDelay><sec>0</sec><nanosec>12000000</nanosec></initialHeartbeatDelay>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
      <nackSupressionDuration><sec>0</sec><nanosec>0</nanosec></nackSupressionDuration>
    </times>
  </data_writer>
  <data_reader profile_name="lan_reliable_reader" is_default_profile="true">
    <times>
      <initialAcknackDelay><sec>0</sec><nanosec>70000000</nanosec></initialAcknackDelay>
      <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
    </times>
  </data_reader>
</profiles>
