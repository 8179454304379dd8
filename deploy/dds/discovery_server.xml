<?xml version="1.0" encoding="UTF-8" ?>
<!-- vpr with a Fast DDS discovery server (Fast DDS 2.9): instead of every participant announcing
     itself to every other (multicast or initial peers), each one registers with one server, which
     tells it only about the participants it shares topics with. For networks without multicast,
     many robots, or Wi-Fi where discovery traffic hurts. docs/deployment.md walks through it.

     The server: run Debian's fast-discovery-server (package fastdds-tools), server id 0, on the
     machine all others can reach (usually the matcher host):
         fast-discovery-server -i 0 -l 127.0.0.1 -p 11811          # single host (as shipped here)
         fast-discovery-server -i 0 -l 192.168.1.10 -p 11811       # the matcher host's LAN address
     Server id 0 gives the GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 (ROS 2's convention for
     ROS_DISCOVERY_SERVER), which ds_client names. Alternatively one vpr process can be the server
     itself (profile ds_server, in vpr-matcher's options dds-profiles FILE and dds-profile ds_server);
     then discovery dies with it, which is why the separate fast-discovery-server is recommended.

     Every other vpr process: options dds-profiles /etc/vpr/discovery_server.xml and dds-profile
     ds_client (XML comments cannot hold two dashes, so the options are written without theirs).

     What to edit for a network (as shipped, everything is on 127.0.0.1, usable on one host):
     1. the server address 127.0.0.1 (port 11811) in ds_client (and in ds_server if used), on every
        machine: the server host's address;
     2. the whitelist 127.0.0.1 of vpr_ds_udp and the metatraffic unicast locator 127.0.0.1 of
        ds_client: this machine's own address on that network. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vpr_ds_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>vpr_ds_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <!-- A discovery server inside a vpr process, with the identity of fast-discovery-server -i 0. -->
  <participant profile_name="ds_server">
    <rtps>
      <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
      <userTransports>
        <transport_id>vpr_ds_udp</transport_id>
        <transport_id>vpr_ds_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SERVER</discoveryProtocol>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <!-- the server address: where clients send their discovery -->
          <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
        </metatrafficUnicastLocatorList>
      </builtin>
    </rtps>
  </participant>

  <!-- A client of the server at 127.0.0.1:11811 with server id 0's GUID prefix. -->
  <participant profile_name="ds_client">
    <rtps>
      <userTransports>
        <transport_id>vpr_ds_udp</transport_id>
        <transport_id>vpr_ds_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <!-- the server address -->
                <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
        </discovery_config>
        <!-- Where the server reaches this client: an explicit unicast locator (port 0 = the
             well-known port of this participant's index) also replaces the default multicast
             discovery locator, so a client joins no multicast group. On a network: this machine's
             own address, as in the whitelist. -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
      </builtin>
    </rtps>
  </participant>
</profiles>
