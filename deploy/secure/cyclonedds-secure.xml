<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS configuration for graspd with DDS Security (docs/security.md): deploy/cyclonedds.xml
  (one host, loopback, tuned for 600 KB depth frames) plus authentication, access control and
  encryption. One file for every graspd process and client; Cyclone substitutes these environment
  variables when it reads the file (from CYCLONEDDS_URI or from dds.config_file alike):
    GRASPD_SECURE_DIR  absolute path of the folder deploy/secure/make-credentials.sh made
    GRASPD_IDENTITY    the identity: one folder in it (graspd, perception, inference, planner,
                       client, mockrobot)
  Without either, creating a participant fails with a message that names the variable.
  The plugins load by bare name: Debian's libddsc also looks in
  /usr/lib/<multiarch>/libddsc0debian/; elsewhere they must be on the library path.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <!-- General, Discovery and Internal: as deploy/cyclonedds.xml (its comments say why); keep
         the two files in step. -->
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <!-- A reliable writer asks its readers to acknowledge only when it has paused 4/5 of this
           interval since its previous write (Cyclone's default 100 ms), or when half of WhcHigh is
           unacknowledged. A worker answering every 50 ms never paused that long, so each of its
           writers held up to 2 MiB of results its reader had long received (RSS grew for minutes).
           At 10 ms every write slower than 125 Hz asks for its acknowledgement at once. -->
      <HeartbeatInterval>10ms</HeartbeatInterval>
      <Watermarks>
        <WhcHigh>4MiB</WhcHigh>
        <WhcHighInit>4MiB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
    <Security>
      <Authentication>
        <Library path="dds_security_auth"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <!-- The first use of each variable says what is missing; Cyclone stops at the first error. -->
        <IdentityCA>file:${GRASPD_SECURE_DIR:?must name the folder of graspd DDS Security credentials (docs/security.md). }/${GRASPD_IDENTITY:?must name the identity: graspd, perception, inference, planner, client or mockrobot (docs/security.md). }/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${GRASPD_SECURE_DIR}/${GRASPD_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${GRASPD_SECURE_DIR}/${GRASPD_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${GRASPD_SECURE_DIR}/${GRASPD_IDENTITY}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${GRASPD_SECURE_DIR}/${GRASPD_IDENTITY}/governance.p7s</Governance>
        <Permissions>file:${GRASPD_SECURE_DIR}/${GRASPD_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
