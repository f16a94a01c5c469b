"""Every command in every task state: accepted where it fits, refused with a reason elsewhere."""

import copy

import pytest

from engine_helpers import RecordingCard, fast_home, quick_profile
from console.cards.sim import SimCard
from console.engine import TaskState as S, connect
from console.gcode.canon import Block, Kind, blocks_to_array

PROGRAM = blocks_to_array([Block(Kind.LINE, 1, end=(0.5, 0.5, -0.1), feed=12.0), Block(Kind.END, 2)])
ALL = set(S)
AMPS_ON = {S.IDLE, S.JOG, S.HOMING, S.AUTO, S.MDI}
QUIET = {S.ESTOP, S.OFF, S.IDLE, S.FAULT}

# command -> (arguments, states where it is accepted)
TABLE = {
    "estop": ({}, ALL),
    "estop_reset": ({}, {S.ESTOP}),
    "machine_on": ({}, {S.OFF}),
    "machine_off": ({}, AMPS_ON),
    "reset": ({}, {S.FAULT}),
    "abort": ({}, ALL),
    "home": ({"axis": "x"}, {S.IDLE}),
    "jog": ({"axis": "y", "direction": 1}, {S.IDLE, S.JOG}),
    "jog_increment": ({"axis": "y", "step": 0.001}, {S.IDLE, S.JOG}),
    "jog_stop": ({}, ALL),
    "set_jog_feed": ({"feed": 6.0}, ALL),
    "open_loop": ({"axis": "y", "dac_counts": 5, "duration_s": 0.1}, {S.IDLE}),
    "set_axis": ({"axis": "x", "kd": 0.03}, QUIET),
    "set_backlash_comp": ({"enabled": True}, QUIET),
    "touch_off": ({"axis": "x", "value": 0.0}, {S.OFF, S.IDLE}),
    "spindle": ({"rpm": 500, "direction": 1}, AMPS_ON),
    "set_feed_override": ({"value": 0.8}, ALL),
    "set_rapid_override": ({"value": 0.5}, ALL),
    "set_single_block": ({"on": True}, ALL),
    "run": ({}, {S.IDLE}),
    "step": ({}, {S.IDLE, S.AUTO, S.MDI}),
    "hold": ({}, {S.AUTO, S.MDI}),
    "resume": ({}, set()),                  # nothing is held in these states
    "mdi": ({"blocks": PROGRAM[:1].tobytes()}, {S.IDLE}),
    "program_begin": ({"program_name": "p", "total": 3}, {S.ESTOP, S.OFF, S.IDLE, S.FAULT, S.JOG, S.HOMING}),
}


def _enter(client, state):
    c = client
    if state == S.ESTOP:
        return c
    assert c.estop_reset().ok
    if state == S.OFF:
        return c
    if state == S.FAULT:
        c.card.inject("link_lost")
        c.sleep(0.02)
        c.card.clear_faults()
        c.engine.homed = [True, True, True]     # only the state matters here
        return c
    assert c.machine_on().ok
    fast_home(c, c.profile)
    assert c.load_program(PROGRAM, "p").ok
    if state == S.JOG:
        assert c.jog("x", 1).ok
    elif state == S.HOMING:
        assert c.home("z").ok
    elif state == S.AUTO:
        assert c.run().ok
    elif state == S.MDI:
        assert c.mdi(PROGRAM[:1]).ok
    c.sleep(0.05)
    return c


@pytest.fixture(scope="module")
def states():
    from console.profile import load_profile
    quick = quick_profile(load_profile("lc30a"))
    out = {}
    for state in S:
        c = connect(quick, virtual=True, card=RecordingCard(SimCard(quick)))
        out[state] = _enter(c, state)
        assert out[state].status().state == state
    return out


@pytest.mark.parametrize("state", list(S), ids=lambda s: s.value)
def test_every_command_in_every_state(states, state):
    wrong = []
    for name, (args, accepted) in TABLE.items():
        c = copy.deepcopy(states[state])
        ack = c.command(name, **args)
        if ack.ok != (state in accepted):
            wrong.append(f"{name} in {state.value}: ok={ack.ok} {ack.reason!r}")
        if not ack.ok:
            assert ack.reason, f"{name} in {state.value} refused without a reason"
            assert c.status().state == state, f"a refused {name} changed the state"
    assert not wrong, "\n".join(wrong)
