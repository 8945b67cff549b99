<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS configuration for graspd on one host (loopback only), tuned for 600 KB depth frames
  (see docs/dds.md). graspd uses this file unless dds.config_file names another or CYCLONEDDS_URI is set.
  For several hosts, copy it, name your network interface instead of "lo", and keep the tuning.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Large datagrams: a 600 KB frame travels in ~10 fragments instead of ~430. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- A killed worker's endpoints are dropped after this (default 10 s): until then a reliable
           writer keeps unacknowledged data for it. -->
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- Up to 4 MiB where net.core.rmem_max allows it; never fail start-up below it. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <!-- A reliable writer asks its readers to acknowledge only when it has paused 4/5 of this
           interval since its previous write (Cyclone's default 100 ms), or when half of WhcHigh is
           unacknowledged. A worker answering every 50 ms never paused that long, so each of its
           writers held up to 2 MiB of results its reader had long received (RSS grew for minutes).
           At 10 ms every write slower than 125 Hz asks for its acknowledgement at once. -->
      <HeartbeatInterval>10ms</HeartbeatInterval>
      <!-- The default 500 kB writer high-water mark is below one frame: every write would wait. -->
      <Watermarks>
        <WhcHigh>4MiB</WhcHigh>
        <WhcHighInit>4MiB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
