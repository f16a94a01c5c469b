"""The task state machine: each command checks the state, then acts, or is refused with the reason."""

from __future__ import annotations

import dataclasses
import math
import time

from console.engine.api import LATER_LIMIT_S, TaskState
from console.engine.faults import axis_max_feed
from console.engine.homing import HomingSource
from console.engine.jog import JogSource
from console.engine.openloop import OpenLoopSource
from console.engine.pitch import validate_pitch_map
from console.engine.validate import check_axis_params
from console.profile import AXES
from console.profile.schema import axis_index as profile_axis_index

S = TaskState
AMPS_ON = (S.IDLE, S.JOG, S.HOMING, S.AUTO, S.MDI)
CLU_PARAMS = {"kp", "ki", "kd", "ff1", "ff2", "gain_factor", "i_limit", "deadband"}


class Refused(Exception):
    """A command that does not fit: the message is the reason in the Ack."""


class Later:
    """A command that finishes in a later sample: poll() gives None while it runs, then (ok, reason).

    The engine keeps cycling meanwhile (issue 20: a blocking reconnect inside the loop sent no frame
    for 322 ms). Wall-clock limit: the card's exchange runs on real time on both engine clocks.
    """

    def __init__(self, name: str, poll, limit_s: float = LATER_LIMIT_S, clock=time.monotonic):
        self.name = name
        self._poll, self._clock = poll, clock
        self._limit_s = limit_s
        self._until = clock() + limit_s

    def poll(self) -> tuple[bool, str] | None:
        out = self._poll()
        if out is None and self._clock() > self._until:
            return False, f"{self.name} did not finish within {self._limit_s:g} s"
        return out


def why_not(eng, allowed) -> str:
    """The reason a command is refused in the present state ("" when it fits)."""
    state = eng.state
    if state in allowed:
        return ""
    return {
        S.ESTOP: "E-stop is active",
        S.OFF: "machine is off",
        S.FAULT: f"fault latched: {eng.fault} (reset first)",
        S.HOMING: "homing in progress",
        S.JOG: "axis is jogging",
        S.AUTO: "program is running",
        S.MDI: "MDI command is running",
        S.IDLE: "machine is idle",
    }[state]


def need(eng, *allowed) -> None:
    reason = why_not(eng, allowed)
    if reason:
        raise Refused(reason)


def axis_index(axis) -> int:
    try:
        return profile_axis_index(axis)
    except ValueError as exc:
        raise Refused(str(exc)) from None


def number(value, name: str, lo: float, hi: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise Refused(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or not lo <= v <= hi:
        raise Refused(f"{name} {v:g} is outside {lo:g}..{hi:g}")
    return v


# ---------------------------------------------------------------- machine
def estop(eng):
    eng.enter_estop("E-stop command")


def estop_reset(eng):
    if eng.state != S.ESTOP:
        raise Refused("not in E-stop")
    if eng.estop_input:
        raise Refused("E-stop input is still open (release the button first)")
    eng.fault = ""
    eng.set_state(S.OFF)


def machine_on(eng):
    if eng.state in AMPS_ON:
        raise Refused("machine is already on")
    need(eng, S.OFF)
    act, trim, comp = eng.actual, eng.pitch.trim, eng.comp
    eng.ref[:] = [act[i] - trim[i] for i in range(3)]     # the servo reference starts where the axis is
    eng.path_ref[:] = [act[i] - comp[i] for i in range(3)]
    eng.clu.reset(eng.raw)
    eng.enabled = True
    eng.client_lost = False
    eng.set_state(S.IDLE)


def machine_off(eng):
    if eng.state == S.OFF:
        raise Refused("machine is already off")
    need(eng, *AMPS_ON)
    eng.drop_amps()
    eng.set_state(S.OFF)


def reset(eng):
    """FAULT -> OFF. A card that reports a latched fault (a serial card's watchdog trip or lost link) is
    reset with the engine: at once (the SimCard), or across samples (a serial card's RESET or
    reconnect: the ack comes when the card has answered, the loop cycling meanwhile)."""
    if eng.state != S.FAULT:
        raise Refused("no fault to reset")
    reading = eng.reading
    if reading is not None and not reading.status.ok:
        why = reading.status.reason or "no reply"
        start = getattr(eng.card, "start_clear_faults", None)
        if start is not None:
            if eng.card.clearing:
                raise Refused("a reset of the card is already in progress")
            start()
            return Later("reset", lambda: _card_cleared(eng, why))
        clear = getattr(eng.card, "clear_faults", None)
        if clear is not None and clear() is False:
            raise Refused(f"the card is still faulted: {why}")
    _leave_fault(eng)


def _card_cleared(eng, why: str) -> tuple[bool, str] | None:
    """The card's side of a reset, polled once per sample."""
    result = eng.card.clear_faults_result()
    if result is None:
        return None
    ok, reason = result
    if not ok:
        return False, f"the card is still faulted: {reason or why}"
    if eng.state != S.FAULT:                 # an E-stop came meanwhile: it is the latch now
        return False, f"reset overtaken: {why_not(eng, ())}"
    _leave_fault(eng)
    return True, ""


def _leave_fault(eng) -> None:
    eng.fault = ""
    eng.faults.overruns_in_row = 0
    eng.set_state(S.OFF)


def abort(eng):
    """Always accepted: whatever moves decelerates to a stop."""
    src = eng.source
    if src is not None:
        src.stop()


# ---------------------------------------------------------------- homing and jog
def home(eng, axis=None):
    need(eng, S.IDLE)
    if axis is None:
        order = [axis_index(a) for a in eng.profile.homing_order]
        order += [i for i in range(3) if i not in order]
    else:
        order = [axis_index(axis)]
    eng.source = HomingSource(eng, order)
    eng.set_state(S.HOMING)


def _jog_source(eng) -> JogSource:
    need(eng, S.IDLE, S.JOG)
    if not isinstance(eng.source, JogSource):
        eng.source = JogSource(eng.profile, eng.ref, eng.homed)
    eng.set_state(S.JOG)
    return eng.source


def _jog_speed_per_s(eng, axis: int, rapid: bool) -> float:
    if not eng.homed[axis]:
        return min(eng.jog_feed, eng.profile.jog_unhomed_feed) / 60.0
    feed = eng.profile.rapid_feed if rapid else eng.jog_feed
    return min(feed, axis_max_feed(eng.profile, eng.profile.axes[AXES[axis]])) / 60.0


def jog(eng, axis, direction, rapid=False):
    i = axis_index(axis)
    if direction not in (1, -1):
        raise Refused(f"jog direction must be +1 or -1, got {direction!r}")
    src = _jog_source(eng)
    src.continuous(i, direction, _jog_speed_per_s(eng, i, bool(rapid)), eng.time_s, eng.profile.jog_ttl_s)


def renew_jog(eng, axis: int, direction: int, rapid: bool) -> bool:
    """A held jog key's renewal through shared memory (ipc.JOG_RENEWALS): True if the jog was renewed.

    Renews only what jog() would leave unchanged but for its deadline: the same continuous jog,
    in the same state, at the same speed. Anything else is refused without a change (the jog
    then ends at its deadline) and the client sends its next jog through the pipe, where it gets
    jog()'s own answer.
    """
    src = eng.source
    if eng.state != S.JOG or not isinstance(src, JogSource):
        return False
    return src.renew(axis, direction, _jog_speed_per_s(eng, axis, rapid), eng.time_s, eng.profile.jog_ttl_s)


def jog_increment(eng, axis, step):
    i = axis_index(axis)
    step = number(step, "step", -1e4, 1e4)
    if step == 0.0:
        raise Refused("step must not be zero")
    src = _jog_source(eng)
    if src.increment(i, step, _jog_speed_per_s(eng, i, False)):
        eng.emit("warning", f"{AXES[i]} jog stops at the soft limit", axis=AXES[i])


def jog_stop(eng, axis=None):
    """Always accepted, as every stop is (a key release may come in any state)."""
    i = None if axis is None else axis_index(axis)
    if isinstance(eng.source, JogSource):
        eng.source.stop(i)


def set_jog_feed(eng, feed):
    eng.jog_feed = number(feed, "jog feed", 1e-6, eng.profile.max_feed)


# ---------------------------------------------------------------- calibration and configuration
def open_loop(eng, axis, dac_counts, duration_s):
    need(eng, S.IDLE)
    i = axis_index(axis)
    dmax = eng.profile.dac_max_counts
    counts = int(number(dac_counts, "dac_counts", -dmax, dmax))
    duration_s = number(duration_s, "duration_s", eng.period_s, 60.0)
    eng.source = OpenLoopSource(eng, i, counts, duration_s)
    eng.set_state(S.JOG)


def set_axis(eng, axis, **params):
    need(eng, S.ESTOP, S.OFF, S.IDLE, S.FAULT)
    i = axis_index(axis)
    unknown = set(params) - CLU_PARAMS - {"backlash", "pitch_map"}
    if unknown:
        raise Refused(f"unknown axis parameter(s): {', '.join(sorted(unknown))}")
    # every value is checked (the loader's bounds) before anything changes: a refusal leaves the axis as it was
    try:
        checked = check_axis_params(params, eng.profile)
    except ValueError as exc:
        raise Refused(f"{AXES[i]} {exc}") from None
    clu = {k: v for k, v in checked.items() if k in CLU_PARAMS}
    changes = {}
    if "backlash" in params:
        changes["backlash"] = checked["backlash"]
    if "gain_factor" in params:
        changes["gain_factor"] = clu["gain_factor"]
    if "pitch_map" in params:
        try:
            changes["pitch_map"] = validate_pitch_map(params["pitch_map"], eng.profile.axes[AXES[i]].pitch)
        except ValueError as exc:
            raise Refused(f"{AXES[i]} {exc}") from None
    if clu:
        eng.clu.set_axis(i, **clu)
    if "pitch_map" in changes:
        eng.pitch.set_map(i, changes["pitch_map"])
    if changes:
        name = AXES[i]
        axes = dict(eng.profile.axes)
        axes[name] = dataclasses.replace(axes[name], **changes)
        eng.profile = dataclasses.replace(eng.profile, axes=axes)


def set_backlash_comp(eng, enabled):
    need(eng, S.ESTOP, S.OFF, S.IDLE, S.FAULT)
    mode = eng.backlash_mode_configured if enabled else "none"
    eng.profile = dataclasses.replace(eng.profile, backlash_mode=mode)


def touch_off(eng, axis, value):
    need(eng, S.OFF, S.IDLE)
    i = axis_index(axis)
    value = number(value, "value", -1e6, 1e6)
    machine = float(eng.actual[i] - eng.pitch.trim[i] - (eng.ref[i] - eng.path_ref[i]))
    eng.work_offset[i] = machine - value
    eng.emit("message", f"G54 {AXES[i]} offset set: {AXES[i]} now reads {value:g}",
             axis=AXES[i], offset=eng.work_offset[i])


def spindle(eng, rpm, direction):
    need(eng, *AMPS_ON)
    rpm = number(rpm, "rpm", 0.0, 1e5)
    if direction not in (-1, 0, 1):
        raise Refused(f"spindle direction must be -1, 0 or 1, got {direction!r}")
    eng.spindle_rpm = rpm if direction else 0.0
    eng.spindle_dir = int(direction) if rpm else 0


def set_feed_override(eng, value):
    eng.feed_override = number(value, "feed override", 0.0, 1.5)
    eng.apply_overrides()


def set_rapid_override(eng, value):
    eng.rapid_override = number(value, "rapid override", 0.0, 1.0)
    eng.apply_overrides()


def set_single_block(eng, on):
    eng.single_block = bool(on)
    eng.apply_overrides()
