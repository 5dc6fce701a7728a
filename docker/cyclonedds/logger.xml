<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration of the logger container of docker/compose.yaml.

     - Bound to this container's address on the compose network (198.18.10.0/24,
       inside the benchmarking range 198.18.0.0/15); no other interface.
     - Multicast off; unicast discovery of the other four containers. Each
       container holds one participant (index 0), so indices 0..9 are plenty.
     - The rest as in config/cyclonedds-loopback.xml: 2 s lease (a stopped
       container is noticed in about 2 s), writer throttling fixed off. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="198.18.10.14"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="198.18.10.10"/>   <!-- clock -->
        <Peer address="198.18.10.11"/>   <!-- plant -->
        <Peer address="198.18.10.12"/>   <!-- arm -->
        <Peer address="198.18.10.13"/>   <!-- controller -->
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <Internal>
      <Watermarks>
        <WhcHigh>2 MB</WhcHigh>
        <WhcHighInit>2 MB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
