<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS for graspd across hosts on a network that carries multicast: hosts find each other
  by multicast discovery, and the data (depth frames, results) goes unicast to the hosts that read
  it, so a frame is never flooded to every machine of the network.
  Copy it to each host (the daemon's, a remote worker's, a client's) as /etc/graspd/cyclonedds.xml
  and name the interface the hosts share ("ip -br addr" names it).
  UDP ports to open for domain D: 7400 + 250 D to 7531 + 250 D, and multicast 239.255.0.1 (the
  discovery group). docs/deploy.md. The tuning is deploy/cyclonedds.xml's (docs/dds.md).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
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
