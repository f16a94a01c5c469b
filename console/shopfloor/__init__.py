"""Shop-floor interfaces: an OPC UA server for one machine, in its own process, reading the engine's status memory."""
