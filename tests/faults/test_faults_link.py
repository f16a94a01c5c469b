"""Card frames replayed, dropped, delayed and duplicated by a proxy while the engine homes and runs a program.

Virtual clock (the card is host-synchronous: it follows however fast the engine
runs). Passing: no following-error trip from old counters, every setpoint the
card applied is the one the host sent for that tick, every setpoint it did not
apply was counted missing, and a link that loses too many frames latches a fault
with the DAC at zero.
"""

from __future__ import annotations

import dataclasses
import threading
import time

import pytest

from faults_tally import FULL
from frame_proxy import Faults, FrameProxy

from console.cards.serial import frames as fr
from console.cards.serial.driver import SerialCard
from console.cards.serial.emulator import CardEmulator
from console.cards.serial.links import PtyLink
from console.cards.sim import SimCard
from console.engine import TaskState as S
from console.engine import connect
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import load_profile


def _near_home(profile):
    """Axes start just off their switches and latch fast: homing is a few seconds of engine time."""
    starts = {"x": -0.2, "y": -0.2, "z": 0.2}
    sim_axes = {n: dataclasses.replace(a, start=starts[n]) for n, a in profile.sim.axes.items()}
    axes = {n: dataclasses.replace(a, homing=dataclasses.replace(
                a.homing, latch_vel=12.0, search_vel=24.0 if a.homing.search_vel > 0 else -24.0))
            for n, a in profile.axes.items()}
    return dataclasses.replace(profile, axes=axes, sim=dataclasses.replace(profile.sim, axes=sim_axes))


PROGRAM = blocks_to_array([
    Block(Kind.RAPID, 1, end=(0.5, 0.5, -0.1), feed=24.0),
    Block(Kind.LINE, 2, end=(1.0, 0.5, -0.1), feed=12.0),
    Block(Kind.ARC, 3, end=(1.0, 1.0, -0.1), center=(1.0, 0.75, 0.0), direction=1, turns=1, feed=12.0),
    Block(Kind.END, 4),
])


class Rig:
    """Emulator (SimCard) on a pty <- proxy <- SerialCard <- virtual engine."""

    def __init__(self, to_host: Faults, to_card: Faults, seed: int):
        self.profile = _near_home(load_profile("lc30a"))
        link = PtyLink()
        self.emu = CardEmulator(SimCard(self.profile), self.profile, link, record=True, seed=seed)
        self.thread = threading.Thread(target=self.emu.serve, daemon=True)
        self.thread.start()
        self.proxy = FrameProxy(link.path, to_host, to_card, seed=seed)
        # generous reply timeout: a loaded test machine must not turn pty latency into lost frames
        self.card = SerialCard(self.proxy.path, self.profile, reply_timeout_s=0.3, watchdog_s=2.0)
        self.card.sent_log = []
        self.client = connect(self.profile, virtual=True, card=self.card)

    def close(self):
        self.client.close()
        self.proxy.close()
        self.emu.stop()
        self.thread.join(5.0)

    def setpoints_lost(self) -> int:
        """Setpoints the card applied differently from what the host sent, plus ticks neither applied nor
        counted missing by the card (from its first applied tick to its last: later ones may still be on the
        wire, earlier ones came before the card had a tick to count a gap from).

        The logs' ticks are the frames' 16 bits, unwrapped here (both logs are in order: the card applies
        no older frame), so a run past 65,536 samples compares each tick with itself, not its namesake."""
        sent = dict(zip(_unwrapped(t for t, _, _ in self.card.sent_log),
                        ((dac, en) for _, dac, en in self.card.sent_log)))
        log = list(self.emu.applied_log)     # the card's thread may still append: one snapshot
        applied = dict(zip(_unwrapped(t for t, _, _ in log), ((dac, en) for _, dac, en in log)))
        wrong = sum(1 for tick, value in applied.items() if sent.get(tick) != value)
        # between the first and the last applied tick: a frame lost before the card's first one is a gap the
        # card cannot see (it has no tick before it to count from; seed 2714 drops tick 0)
        first, last = (min(applied), max(applied)) if applied else (0, -1)
        unseen = sum(1 for tick in sent if first <= tick <= last and tick not in applied)
        return wrong + max(0, unseen - self.emu.rx_missing)


def _unwrapped(ticks):
    """16-bit frame ticks, in order, as a count that keeps rising past 65,535."""
    base, last = 0, None
    for tick in ticks:
        if last is not None and tick < last and last - tick > 0x8000:
            base += 0x10000
        last = tick
        yield base + tick


def _home_and_run(client):
    assert client.estop_reset().ok and client.machine_on().ok
    assert client.home().ok
    assert client.wait_until(lambda s: s.state != S.HOMING, 300.0, 0.5)
    st = client.status()
    if st.state == S.FAULT:
        return st
    assert all(st.homed), st
    assert client.load_program(PROGRAM, "square").ok
    assert client.run().ok
    client.wait_until(lambda s: s.state != S.AUTO, 300.0, 0.5)
    return client.status()


MESSY = {   # every kind of trouble, at rates a bad cable or a confused proxy could produce
    "replay": (Faults(replay=0.05, replay_age=30), Faults()),
    "duplicate": (Faults(duplicate=0.05), Faults(duplicate=0.03)),
    "delay": (Faults(delay=0.03, delay_frames=1), Faults()),
    "drop": (Faults(drop=0.01), Faults(drop=0.01)),
    # all at once: three misses in a row can happen, and then the link is lost (latched, DAC 0)
    "all": (Faults(replay=0.02, duplicate=0.02, delay=0.01, drop=0.005),
            Faults(duplicate=0.02, delay=0.01, drop=0.005)),
}
MAY_LOSE_THE_LINK = {"all"}


@pytest.mark.parametrize("name", MESSY if FULL else ("replay", "all"))
def test_a_messy_link_moves_nothing_from_old_frames(name, tally):
    to_host, to_card = MESSY[name]
    seed = hash(name) & 0xFFFF          # hash() differs per process: the seed is named when a check fails
    rig = Rig(to_host, to_card, seed=seed)
    try:
        st = _home_and_run(rig.client)
        counts = rig.proxy.counts()
        stats = rig.card.stats()
        lost = rig.setpoints_lost()
    finally:
        rig.close()
    tally["runs"] += 1
    tally["setpoints_lost"] += lost
    for key in ("replayed", "dropped", "delayed", "duplicated"):
        tally[f"frames_{key}"] += counts["to_host"][key] + counts["to_card"][key]
    tally["stale_discarded"] += stats["stale"]
    if st.state == S.FAULT:
        tally["faults_latched"] += 1
    assert "following error" not in st.fault, (seed, st.fault, counts, stats)
    assert lost == 0, (seed, counts, stats)
    if st.state == S.FAULT and name in MAY_LOSE_THE_LINK:
        assert st.fault.startswith("card lost: card link lost") and st.dac == (0, 0, 0) and not st.enabled
        return
    assert st.state == S.IDLE and not st.fault, (st.fault, counts, stats)
    injected_to_host = counts["to_host"]
    if injected_to_host["replayed"] or injected_to_host["duplicated"]:
        assert stats["stale"] >= 1                       # they were seen and thrown away
    assert st.machine_pos[:2] == pytest.approx((1.0, 1.0), abs=0.01)


def test_a_link_that_loses_many_frames_latches_a_fault_with_the_dac_at_zero(tally):
    rig = Rig(Faults(drop=0.4), Faults(), seed=7)
    try:
        client = rig.client
        assert client.estop_reset().ok and client.machine_on().ok
        client.wait_until(lambda s: s.state == S.FAULT, 30.0, 0.1)
        st = client.status()
        lost = rig.setpoints_lost()
        time.sleep(2 * rig.card.watchdog_s)          # the host stopped sending: the card's watchdog acts
        card_side = (rig.emu.fault, list(rig.emu.dac), rig.emu.enable)
    finally:
        rig.close()
    tally["runs"] += 1
    tally["setpoints_lost"] += lost
    assert st.state == S.FAULT and "card" in st.fault, st
    tally["faults_latched"] += 1
    assert st.dac == (0, 0, 0) and not st.enabled
    assert card_side == (fr.FAULT_WATCHDOG, [0, 0, 0], False)   # and the card zeroed itself
    assert lost == 0


def test_the_accounting_of_a_run_past_65536_samples_compares_each_tick_with_itself():
    """The frames carry 16 bits of the tick: keyed by those, the second lap's missing frame met the
    first lap's applied one of the same number and counted a 'lost' setpoint that was not."""
    from types import SimpleNamespace
    n, gone = 70_000, 65_536 + 5                      # one frame lost on the way, in the second lap
    sent = [(t & 0xFFFF, [t % 97, 0, 0], True) for t in range(n)]
    applied = [row for t, row in enumerate(sent) if t != gone]
    rig = SimpleNamespace(card=SimpleNamespace(sent_log=sent),
                          emu=SimpleNamespace(applied_log=applied, rx_missing=1))
    assert Rig.setpoints_lost(rig) == 0
    wrong = list(applied)
    wrong[70] = (wrong[70][0], [1, 2, 3], True)        # and a setpoint applied differently is still one
    assert Rig.setpoints_lost(SimpleNamespace(card=rig.card, emu=SimpleNamespace(applied_log=wrong,
                                                                                 rx_missing=1))) == 1
