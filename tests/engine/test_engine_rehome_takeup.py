"""Homing again after a program: the DRO reads the home offsets, not the program's backlash takeup (issue 20's soak)."""

import pytest

from console.cards.sim import SimCard
from console.engine import TaskState as S, connect
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import AXES, load_profile


def test_homing_after_a_program_ends_on_the_home_offsets():
    profile = load_profile("lc30a")
    client = connect(profile, card=SimCard(profile))
    try:
        assert client.estop_reset().ok and client.machine_on().ok and client.home().ok
        assert client.wait_until(lambda s: s.state != S.HOMING, 600.0, 0.1)
        home = tuple(profile.axes[a].homing.offset for a in AXES)
        assert client.status().machine_pos == pytest.approx(home, abs=5e-4)
        # out and back: every axis reverses, so the program leaves its takeups in the mechanics
        moves = [Block(Kind.LINE, 1, end=(0.5, 0.4, -0.3), feed=30.0),
                 Block(Kind.LINE, 2, end=(0.2, 0.1, -0.1), feed=30.0), Block(Kind.END, 3)]
        assert client.mdi(blocks_to_array(moves)).ok
        assert client.wait_until(lambda s: s.state == S.IDLE, 120.0, 0.1)
        assert client.status().machine_pos == pytest.approx((0.2, 0.1, -0.1), abs=5e-4)
        assert client.home().ok
        assert client.wait_until(lambda s: s.state != S.HOMING, 600.0, 0.1)
        client.sleep(0.3)
        st = client.status()
        assert st.state == S.IDLE and all(st.homed)
        assert st.machine_pos == pytest.approx(home, abs=5e-4) and st.commanded_pos == pytest.approx(home, abs=5e-4)
    finally:
        client.close()
