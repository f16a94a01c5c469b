"""Task state transitions and refusals on the virtual clock."""

import numpy as np
import pytest

from engine_helpers import fast_home
from console.engine import TaskState as S
from console.gcode.canon import Block, Kind, blocks_to_array


def test_starts_in_estop_with_amps_off(client):
    st = client.status()
    assert st.state == S.ESTOP and not st.enabled and st.dac == (0, 0, 0)
    assert client.card.writes[-1][1:] == ([0, 0, 0], False)


def test_estop_reset_machine_on_off_cycle(client):
    assert client.machine_on().reason == "E-stop is active"
    assert client.estop_reset().ok
    assert client.status().state == S.OFF
    assert client.estop_reset().reason == "not in E-stop"
    assert client.machine_off().reason == "machine is already off"
    assert client.machine_on().ok
    st = client.status()
    assert st.state == S.IDLE and st.enabled
    assert client.machine_on().reason == "machine is already on"
    assert client.machine_off().ok
    assert client.status().state == S.OFF and not client.status().enabled
    assert client.estop().ok
    assert client.status().state == S.ESTOP


@pytest.mark.parametrize("name,args", [
    ("home", {}), ("jog", {"axis": "x", "direction": 1}), ("jog_increment", {"axis": "x", "step": 0.001}),
    ("open_loop", {"axis": "x", "dac_counts": 10, "duration_s": 0.1}), ("run", {}),
    ("spindle", {"rpm": 1000, "direction": 1}),
])
def test_motion_refused_when_off_or_estop(client, name, args):
    assert client.command(name, **args).reason == "E-stop is active"
    client.estop_reset()
    assert client.command(name, **args).reason == "machine is off"


def test_reset_only_clears_a_fault(on):
    assert on.reset().reason == "no fault to reset"
    on.card.inject("link_lost")
    on.sleep(0.02)
    st = on.status()
    assert st.state == S.FAULT and st.fault.startswith("card lost")
    assert on.machine_on().reason.startswith("fault latched: card lost")
    on.card.clear_faults()
    assert on.reset().ok
    assert on.status().state == S.OFF and on.status().fault == ""


def test_bad_arguments_are_refused_not_raised(on):
    assert on.jog("w", 1).reason.startswith("unknown axis")
    assert on.jog("x", 2).reason.startswith("jog direction")
    assert on.jog_increment("x", 0).reason == "step must not be zero"
    assert on.jog_increment("x", "abc").reason.startswith("step must be a number")
    assert on.set_feed_override(2.0).reason.startswith("feed override 2 is outside")
    assert on.set_rapid_override(-0.1).reason.startswith("rapid override")
    assert on.command("nonsense").reason == "unknown command 'nonsense'"
    assert on.command("jog", axis="x").reason.startswith("bad arguments for jog")
    assert on.open_loop("x", 1000, 0.1).reason.startswith("dac_counts 1000 is outside")
    assert on.set_axis("x", colour=1).reason.startswith("unknown axis parameter")
    assert on.status().state == S.IDLE


def test_unhomed_refusals(on):
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 1.0, -1.0), feed=10.0), Block(Kind.END, 2)])
    assert on.run().reason == "no program loaded"
    assert on.load_program(blocks, "t").ok
    assert on.run().reason == "not homed"
    assert on.step().reason == "not homed"
    assert on.mdi(blocks[:1]).reason == "not homed"
    assert on.hold().reason == "nothing is running"
    assert on.resume().reason == "nothing to resume"


def test_load_program_refuses_leaving_soft_limits(on):
    bad = blocks_to_array([Block(Kind.LINE, 1, end=(13.0, 1.0, -1.0), feed=10.0)])
    ack = on.load_program(bad, "bad")
    assert not ack.ok and "x soft limits" in ack.reason
    assert on.load_program(np.zeros(3), "junk").reason == "blocks must be a BLOCK_DTYPE array"


def test_busy_states_refuse_other_modes(on):
    assert on.jog("x", 1).ok
    assert on.status().state == S.JOG
    assert on.home().reason == "axis is jogging"
    assert on.open_loop("y", 5, 0.1).reason == "axis is jogging"
    assert on.jog_stop().ok
    on.sleep(1.0)
    assert on.status().state == S.IDLE
    assert on.home().ok
    assert on.status().state == S.HOMING
    assert on.jog("x", 1).reason == "homing in progress"
    assert on.home().reason == "homing in progress"
    assert on.abort().ok
    on.sleep(2.0)
    st = on.status()
    assert st.state == S.IDLE and not any(st.homed)


def test_touch_off_sets_work_offset(on):
    assert on.jog_increment("x", 0.01).ok
    on.sleep(2.0)
    assert on.touch_off("x", 1.0).ok
    st = on.status()
    assert st.machine_pos[0] - st.work_offset[0] == pytest.approx(1.0)


def test_spindle_and_overrides(on):
    assert on.spindle(1200, 1).ok
    assert on.set_feed_override(0.5).ok and on.set_rapid_override(0.25).ok
    st = on.status()
    assert (st.spindle_rpm, st.spindle_dir, st.feed_override, st.rapid_override) == (1200, 1, 0.5, 0.25)
    assert on.spindle(-5, 1).reason.startswith("rpm -5 is outside")
    assert on.spindle(0, 0).ok and on.status().spindle_rpm == 0


@pytest.mark.parametrize("stop", ["estop", "machine_off", "fault"])
def test_the_spindle_stops_when_the_amps_drop(on, stop):
    assert on.spindle(1200, 1).ok
    if stop == "fault":
        on.card.inject("link_lost")
    else:
        assert getattr(on, stop)().ok
    on.sleep(0.05)
    st = on.status()
    assert st.state in (S.ESTOP, S.OFF, S.FAULT) and (st.spindle_rpm, st.spindle_dir) == (0, 0)   # off, as the relay is


def test_set_axis_changes_gains_only_when_not_moving(on):
    assert on.set_axis("x", kp=1.2, backlash=0.02).ok
    assert on.engine.profile.axes["x"].backlash == 0.02
    assert on.jog("x", 1).ok
    assert on.set_axis("x", kp=1.0).reason == "axis is jogging"


def test_open_loop_drives_one_axis_then_holds(on):
    assert on.open_loop("x", 20, 0.2).ok
    on.sleep(0.1)
    assert on.status().dac[0] == 20
    on.sleep(0.5)
    st = on.status()
    assert st.state == S.IDLE and st.machine_pos[0] > 0.005
    moved = st.machine_pos[0]
    on.sleep(0.5)
    assert on.status().machine_pos[0] == pytest.approx(moved, abs=3e-4)   # the loop holds it there


def test_homing_then_motion_allowed(on, profile):
    events = fast_home(on, profile)
    assert [e.data["axis"] for e in events if e.kind == "homed"] == list(profile.homing_order)
    assert on.status().state == S.IDLE


def test_program_commands_work_through_command_too(on):
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 1.0, -1.0), feed=10.0), Block(Kind.END, 2)])
    assert on.command("load_program", blocks=blocks, name="via command").ok
    assert on.status().program_name == "via command"
    assert on.command("mdi", blocks=blocks[:1]).reason == "not homed"
    assert on.command("load_program", blocks=blocks, colour=1).reason.startswith("bad arguments")


def test_reset_resets_a_faulted_card_with_the_engine(on):
    on.card.inject("link_lost")
    on.sleep(0.02)
    assert on.status().state == S.FAULT
    assert on.reset().ok                      # the engine asked the card to clear its latch
    on.sleep(0.02)
    st = on.status()
    assert st.state == S.OFF and st.fault == ""


def test_reset_is_refused_while_the_card_stays_faulted(on):
    on.card.inject("link_lost")
    on.sleep(0.02)
    on.card.clear_faults = lambda: False      # a serial card that does not answer its RESET
    ack = on.reset()
    assert not ack.ok and ack.reason.startswith("the card is still faulted")
    assert on.status().state == S.FAULT
