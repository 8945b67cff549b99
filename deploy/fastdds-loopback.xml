<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile that reaches graspd on this host (graspd's built-in Cyclone config is loopback
  only, without multicast). For ROS 2 with rmw_fastrtps (docs/ros2.md):
    export FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/graspd/deploy/fastdds-loopback.xml
  graspd-fastdds-client reads it with  profile FILE  (the integration tests do).
  UDPv4 on 127.0.0.1 only, no shared memory (graspd's Cyclone has none), discovery by unicast to
  127.0.0.1 on the ports of participant ids 0..60 (Cyclone's MaxAutoParticipantIndex in graspd's config).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>graspd_loopback_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>61</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="graspd_loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>graspd_loopback_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <initialPeersList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
