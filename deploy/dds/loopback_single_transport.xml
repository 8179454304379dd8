<?xml version="1.0" encoding="UTF-8" ?>
<!-- vpr loopback profiles with ONE transport each, for tests, benchmarks and diagnosis (is it the UDP or
     the shared-memory path?). loopback.xml runs both: discovery over UDP 127.0.0.1, user data over
     shared memory between processes of one host. Here:
       loopback_udp  everything over UDPv4 on 127.0.0.1 (as between two hosts, without the network)
       loopback_shm  everything over shared memory, discovery included (no socket at all)
     Same buffers, segment size, initial peer range and announcement period as loopback.xml. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vpr_udp_loopback_only</transport_id>
      <type>UDPv4</type>
      <receiveBufferSize>4194304</receiveBufferSize>
      <sendBufferSize>4194304</sendBufferSize>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>vpr_shm_only</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="loopback_udp">
    <rtps>
      <userTransports><transport_id>vpr_udp_loopback_only</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
  <participant profile_name="loopback_shm">
    <rtps>
      <userTransports><transport_id>vpr_shm_only</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
