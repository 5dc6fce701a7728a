<?xml version="1.0" encoding="UTF-8"?>
<!-- hexsim's default Cyclone DDS configuration: everything stays on this machine.

     - Only the loopback interface (127.0.0.1) is used: no other interface is
       ever opened, so a run sends nothing off the host.
     - Multicast is off; discovery is unicast to 127.0.0.1 on the ports of
       participant indices 0..MaxAutoParticipantIndex. Each participant takes
       the first free index, so up to 100 participants could share one domain
       on one host, but a run is 6 of them (five services and the launcher)
       and what limits a domain is discovery under load, not the indices:
       every participant discovers every other (partitions do not spare
       that) and must renew its 2 s lease (below) while they all start.
       Measured on a 2-core host (tests/bench/startup, docs/decisions.md):
       8 runs at once complete, each identical to its solo run; 12 or 16 at
       once all failed at start-up (leases expiring under the CPU load, so
       discovery never settled). `hexsim run` therefore admits at most 8
       runs at once per domain on a host and refuses more ("DDS domain N is
       full"): give concurrent runs beyond that another domain id.
     - Writer throttling must never trigger: hexsim writes from inside Cyclone
       listeners (on the receive thread), and a writer blocked there on its
       history's high-water mark would block the very thread that processes
       the acknowledgements that would unblock it. hexsim's stream writers
       never hold more than W + 1 steps' worth unacknowledged (W <= 512; about
       350 B of mass properties per step, 650 B per logged record), well
       under 0.5 MB; the high-water mark is fixed well above that.
     - A deleted writer lingers at most 100 ms for unacknowledged data (Cyclone's
       default is 1 s): when a run ends, everything that matters has been
       acknowledged by the step protocol, and a reader that has just gone away
       (a killed peer) must not hold a service's exit up.
     - The participant lease is short so that a killed process is noticed in
       about 2 s (the clock also uses writer liveliness and a step deadline).
     - Receive buffers of 128 KiB (Cyclone's default is 1 MiB): each receive
       thread fills its buffer message by message and takes a new one only
       when it is full, so a thread that receives little keeps one buffer for
       minutes while its pages are touched one by one: resident memory crept
       up by as much as a buffer (measured: ~750 KiB per service over
       1,000,000 steps) although nothing leaked. 128 KiB bounds that creep. A
       chunk (the room one received datagram may take) of 32 KiB is twice the
       largest datagram Cyclone sends by default (MaxMessageSize 14,720 B);
       a peer configured with larger datagrams would need a larger chunk.
       See docs/decisions.md.

     Use it with `--dds-config FILE` or CYCLONEDDS_URI=file://FILE. For runs
     across hosts, write one configuration per host instead (see docs/protocol.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>99</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <Sizing>
      <ReceiveBufferSize>128 KiB</ReceiveBufferSize>
      <ReceiveBufferChunkSize>32 KiB</ReceiveBufferChunkSize>
    </Sizing>
    <Internal>
      <WriterLingerDuration>100 ms</WriterLingerDuration>
      <Watermarks>
        <WhcHigh>2 MB</WhcHigh>
        <WhcHighInit>2 MB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
