<?xml version="1.0" encoding="UTF-8"?>
<!-- hexsim's Fast DDS profile (for services/fastdds/hexsim-controller-fastdds): the
     Fast DDS twin of config/cyclonedds-loopback.xml, so that a Fast DDS participant
     stays on this machine and finds the Cyclone DDS participants of a run.

     - No builtin transports (they would add shared memory and UDP on every
       interface); one UDPv4 transport whitelisted to 127.0.0.1, and every
       locator is 127.0.0.1: nothing is bound to another address, nothing sent
       off the host. Shared memory would not talk to Cyclone anyway.
     - No multicast: discovery is unicast to 127.0.0.1 on the ports of
       participant ids 0..99 (maxInitialPeersRange 100), the range Cyclone's
       configuration uses (MaxAutoParticipantIndex 99). Both implementations put
       participant i of domain d on port 7400 + 250 d + 10 + 2 i (discovery) and
       one more (data), so each finds the other wherever it started.
     - Participant lease 10 s, announced every 0.5 s. A controller that dies is
       still noticed by the clock within about 2 s: its StepAck writer's
       liveliness (automatic, 2 s, asserted every 0.5 s: the writer QoS in
       services/fastdds) runs out. The participant's lease is longer than
       Cyclone's 2 s because of a pause: a process stopped longer than a lease
       (a loaded host at start-up) is forgotten by Cyclone, which then asks for
       its discovery data again, while Fast DDS, which catches up on the traffic
       queued for it before it checks its own leases, has not forgotten Cyclone
       and does not send again what Cyclone had acknowledged: the controller's
       endpoints would never be known to the clock again. With 10 s, a pause
       shorter than that loses only the writers' liveliness, which the clock
       waits out before the run (tests/integration/startup-pause.sh, case 5).
     - Data sharing (Fast DDS's shared-memory delivery) off on every endpoint.

     The profile name the controller asks for is "hexsim_loopback". -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hexsim_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>100</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hexsim_loopback">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hexsim_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="hexsim_writer" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>

    <data_reader profile_name="hexsim_reader" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
