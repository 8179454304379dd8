<?xml version="1.0" encoding="UTF-8" ?>
<!-- Eclipse Cyclone DDS (0.10) loopback configuration: the Cyclone side of the project's loopback
     profile (deploy/dds/loopback.xml), for a ROS 2 camera under rmw_cyclonedds_cpp or the test
     camera tests/extractor/cyclone/vpr_cyclone_camera on the same host as vpr-extractor.
     Use it with  CYCLONEDDS_URI=file:///path/to/deploy/dds/cyclonedds-loopback.xml

     Interoperation with Fast DDS (measured, docs/deployment.md "Cyclone DDS cameras"):
     - both vendors use the RTPS well-known ports: domain d, participant index i ->
       discovery (metatraffic) unicast 7400 + 250 d + 10 + 2 i, user data 7400 + 250 d + 11 + 2 i;
     - ParticipantIndex auto: Cyclone takes the lowest index whose ports are free, so it steps over
       the indices Fast DDS participants already hold;
     - Peers 127.0.0.1 without a port: Cyclone sends its discovery to 127.0.0.1 on the ports of
       indices 0 .. MaxAutoParticipantIndex - 1, which reaches every Fast DDS participant; Fast DDS
       (initial peers 127.0.0.1, indices 0..3) answers any participant that contacted it, so one
       direction is enough (measured: Cyclone at index 10, or without Peers, still matched);
     - Cyclone 0.10 binds its receive sockets to 0.0.0.0 even so (no option binds them to the
       interface); it announces and sends to 127.0.0.1 only;
     - no shared memory between the vendors: images go over UDP loopback, so the Fast DDS reader needs
       the 4 MiB receive buffer of deploy/dds/loopback.xml (net.core.rmem_max >= 4 MiB). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <!-- Only the loopback interface: the only address Cyclone announces and sends to. -->
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
