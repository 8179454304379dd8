<?xml version="1.0" encoding="UTF-8" ?>
<!-- vpr loopback profile: everything stays on this host. UDPv4 bound to 127.0.0.1 plus shared memory
     (16 MiB segments: ~100 KB descriptors and MB-sized images go back to back without stalling),
     discovery by unicast to 127.0.0.1, no multicast, no builtin transports. Used by every test, the
     demo and the benchmarks. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vpr_udp_loopback</transport_id>
      <type>UDPv4</type>
      <receiveBufferSize>4194304</receiveBufferSize>
      <sendBufferSize>4194304</sendBufferSize>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <!-- Announce to the first 32 participant ports of 127.0.0.1, not Fast DDS's default 4: a process
           numbers its participants 0, 1, 2, ... without reuse, and processes of one host take the
           next free ports, so a fifth participant on the host was never found (measured). -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>vpr_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>vpr_udp_loopback</transport_id>
        <transport_id>vpr_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <!-- An explicit metatraffic unicast locator (port 0 = the well-known port of this participant
             index) replaces the default multicast discovery locators: no multicast at all. -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <!-- Announce every second instead of every 3 s: a newly started process finds the running
             services within about a second even when its first announcements are missed. -->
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
</profiles>
