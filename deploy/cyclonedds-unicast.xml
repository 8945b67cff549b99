<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS for graspd across hosts, without multicast: every host lists the others as peers.
  Copy it to each host (the daemon's, a remote worker's, a client's) as /etc/graspd/cyclonedds.xml:
    - NetworkInterface: the interface the hosts share ("ip -br addr" names it);
    - Peers: the addresses of the other hosts (a host's own address may stay in the list).
  UDP ports to open for domain D: 7400 + 250 D to 7531 + 250 D (discovery and data of up to 61
  participants per host: graspd, its workers and clients each are one). docs/deploy.md.
  The tuning is deploy/cyclonedds.xml's (600 KB depth frames; docs/dds.md).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <!-- Fixed ports per participant (7410 + 250 D + 2 i): peers find each other by them. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.168.1.10"/>  <!-- the robot: graspd -->
        <Peer address="192.168.1.20"/>  <!-- the inference server -->
      </Peers>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <HeartbeatInterval>10ms</HeartbeatInterval>
      <Watermarks>
        <WhcHigh>4MiB</WhcHigh>
        <WhcHighInit>4MiB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
