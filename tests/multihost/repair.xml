<!-- Repair timing for a lock-stepped run over lossy links: the <Internal> elements
     tests/bench/lossy adds to each host's Cyclone configuration (see docs/decisions.md,
     "Lossy links"). A lost sample on the critical path stalls the lock step until the
     reader learns of it from a heartbeat and its NACK is answered: so a writer with
     unacknowledged data sends heartbeats from 1 ms after a write on (every 10 ms at
     most while it writes on), the reader NACKs at once, and repeats a NACK whose
     retransmission was lost after 10 ms (Cyclone's defaults: heartbeats scheduled no
     sooner than 20 ms, 100 ms apart; NACKs repeated after 1 s). -->
<HeartbeatInterval min="1 ms" minsched="1 ms" max="100 ms">10 ms</HeartbeatInterval>
<NackDelay>0 s</NackDelay>
<AutoReschedNackDelay>10 ms</AutoReschedNackDelay>
