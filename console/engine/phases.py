"""The phases of one engine sample, each timed every sample and published beside its lateness."""

PHASES = ("read", "unwrap", "faults", "planner", "clu", "write", "publish")
READ, UNWRAP, FAULTS, PLANNER, CLU, WRITE, PUBLISH = range(len(PHASES))
