<!-- Repair timing for a lock-stepped run over lossy links: the <Internal> elements the
     multi-host tests' configurations carry (tests/multihost/lib.sh, docs/deployment.md,
     docs/decisions.md "Lossy links"). A lost sample on the critical path stalls the lock
     step until the reader learns of the loss, from the writer's next heartbeat, and its
     NACK is answered: the stall is about one heartbeat interval. So a writer with data not
     yet acknowledged sends a heartbeat every 1 ms (at most every 0.5 ms), the reader NACKs
     at once and repeats a NACK whose retransmission was lost after 3 ms. Cyclone's
     defaults: heartbeats 100 ms apart, scheduled no sooner than 20 ms; NACKs repeated
     after 1 s. -->
<HeartbeatInterval min="0.5 ms" minsched="0.5 ms" max="100 ms">1 ms</HeartbeatInterval>
<NackDelay>0 s</NackDelay>
<AutoReschedNackDelay>3 ms</AutoReschedNackDelay>
