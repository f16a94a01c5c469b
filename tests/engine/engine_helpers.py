"""Engine test helpers (a uniquely named module: every test area has its own conftest)."""

import dataclasses


class RecordingCard:
    """Wraps a card; keeps every write as (sample number, dac list, enable)."""

    def __init__(self, card):
        self.inner = card
        self.name = card.name
        self.writes = []

    def open(self):
        self.inner.open()

    def close(self):
        self.inner.close()

    def read(self):
        return self.inner.read()

    def write(self, dac_counts, enable):
        self.writes.append((len(self.writes) + 1, list(dac_counts), bool(enable)))
        self.inner.write(dac_counts, enable)

    def arm_index(self, axis):
        self.inner.arm_index(axis)

    def __getattr__(self, name):       # inject, set_estop_input, true_table_pos, ...
        if name == "inner" or name.startswith("__"):
            raise AttributeError(name)     # (copy.deepcopy probes before inner exists)
        return getattr(self.inner, name)


def sim_start(profile, **starts):
    """A profile whose simulated axes start elsewhere (x=..., y=..., z=...)."""
    axes = dict(profile.sim.axes)
    for name, pos in starts.items():
        axes[name] = dataclasses.replace(axes[name], start=pos)
    return dataclasses.replace(profile, sim=dataclasses.replace(profile.sim, axes=axes))


def fast_home(client, profile):
    """Home every axis; returns the events."""
    assert client.home().ok
    assert client.wait_until(lambda s: s.state.value != "HOMING", 200.0, 0.5)
    assert all(client.status().homed)
    return client.events()


def quick_profile(profile):
    """Axes start near their switches and latch fast, so homing takes a few seconds of engine time."""
    quick = sim_start(profile, x=-0.2, y=-0.2, z=0.2)
    axes = {n: dataclasses.replace(a, homing=dataclasses.replace(
                a.homing, latch_vel=12.0, search_vel=24.0 if a.homing.search_vel > 0 else -24.0))
            for n, a in quick.axes.items()}
    return dataclasses.replace(quick, axes=axes)



def seqlock_writer(name, sample_hz, stop):
    """A process that publishes generation n in every field, as fast as it can, until stop is set."""
    import numpy as np

    from console.engine.ipc import EngineShm
    from console.engine.status_layout import VECTOR_LEN
    shm = EngineShm.attach(name, sample_hz)
    vec = np.zeros(VECTOR_LEN)
    n = 0
    while not stop.is_set():
        n += 1
        vec[:] = n
        shm.publish(vec, str(n).encode())
    shm.close()
