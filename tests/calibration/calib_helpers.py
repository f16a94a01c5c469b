"""Shared values for the calibration tests (a uniquely named module: pytest puts this folder on sys.path)."""

# Start the simulated axes near their home switches: homing (needed before programs) then takes
# a few seconds of engine time instead of ~80 (the tests' CPU budget, not a different machine).
NEAR_HOME = {"sim.axes.x.start": 0.4, "sim.axes.y.start": 0.4, "sim.axes.z.start": -0.4}


class StatusOverride:
    """A client whose status() reports some fields otherwise (a card without a table sensor, a serial card)."""

    def __init__(self, client, **fields):
        self._c = client
        self._fields = fields

    def __getattr__(self, name):
        return getattr(self._c, name)

    def status(self):
        import dataclasses
        return dataclasses.replace(self._c.status(), **self._fields)
