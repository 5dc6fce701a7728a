# One executable per co-simulation service.
